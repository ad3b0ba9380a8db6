#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "analysis/sensitivity.hpp"
#include "numerics/sobol_sequence.hpp"

using namespace graincal;

namespace {

using Point = std::vector<double>;

// Wraps a pointwise function of unit coordinates into a BatchModel.
BatchModel batch(std::function<Point(const Point&)> f) {
  return [f](const std::vector<Point>& points) {
    std::vector<Point> out;
    for (const auto& p : points) out.push_back(f(p));
    return out;
  };
}

constexpr double pi = std::numbers::pi;
constexpr double ishigami_a = 7, ishigami_b = 0.1;

// Ishigami and Homma 1990: f = sin x1 + a sin^2 x2 + b x3^4 sin x1 on [-pi, pi]^3.
Point ishigami(const Point& u) {
  const double x1 = -pi + 2 * pi * u[0], x2 = -pi + 2 * pi * u[1], x3 = -pi + 2 * pi * u[2];
  return {std::sin(x1) + ishigami_a * std::sin(x2) * std::sin(x2) +
          ishigami_b * std::pow(x3, 4) * std::sin(x1)};
}

// Analytic partial variances (Sobol and Levitan 1999; Saltelli et al. 2008, Global
// Sensitivity Analysis: The Primer, sec. 4.9): V1 = (1 + b pi^4/5)^2 / 2, V2 = a^2/8, V3 = 0,
// V13 = b^2 pi^8 (1/18 - 1/50) = 8 b^2 pi^8 / 225, the only interaction.
struct IshigamiIndices {
  double s1[3], st[3];
};
IshigamiIndices ishigami_analytic() {
  const double a = ishigami_a, b = ishigami_b;
  const double v1 = 0.5 * std::pow(1 + b * std::pow(pi, 4) / 5, 2);
  const double v2 = a * a / 8;
  const double v13 = 8 * b * b * std::pow(pi, 8) / 225;
  const double v = v1 + v2 + v13;
  return {{v1 / v, v2 / v, 0.0}, {(v1 + v13) / v, v2 / v, v13 / v}};
}

}  // namespace

TEST(SobolSequence, FirstPointsMatchTheUnscrambledSequence) {
  // Gray-code Sobol points of dimensions 1 and 2 (as scipy.stats.qmc.Sobol(scramble=False)).
  const double expected[8][2] = {{0, 0},         {0.5, 0.5},     {0.75, 0.25},   {0.25, 0.75},
                                 {0.375, 0.375}, {0.875, 0.875}, {0.625, 0.125}, {0.125, 0.625}};
  const auto points = sobol_points(8, 2);
  for (int n = 0; n < 8; ++n)
    for (int d = 0; d < 2; ++d) EXPECT_EQ(points[n][d], expected[n][d]) << "point " << n << " dim " << d;
}

TEST(SobolSequence, FirstTwoDimensionsFormAZeroMTwoNet) {
  // Sobol's first two dimensions are a (0,m,2)-net: each elementary box of area 2^-m holds
  // exactly one of the first 2^m points (Niederreiter 1992, ch. 4). Checked with and without
  // a digital shift, which preserves it.
  const int m = 8;
  for (std::uint64_t shift : {std::uint64_t{0}, std::uint64_t{42}}) {
    const auto points = sobol_points(1u << m, 2, shift);
    for (int p = 0; p <= m; ++p) {
      std::set<std::pair<long, long>> boxes;
      for (const auto& x : points)
        boxes.insert({static_cast<long>(std::ldexp(x[0], p)), static_cast<long>(std::ldexp(x[1], m - p))});
      EXPECT_EQ(boxes.size(), 1u << m) << "shift " << shift << " split " << p;
    }
  }
}

TEST(SobolSequence, EveryDimensionIsStratified) {
  // Each coordinate of the first 2^m points puts one point in each interval [j/2^m, (j+1)/2^m).
  const int m = 10;
  const auto points = sobol_points(1u << m, sobol_max_dimensions, 7);
  for (std::size_t d = 0; d < sobol_max_dimensions; ++d) {
    std::set<long> cells;
    for (const auto& x : points) cells.insert(static_cast<long>(std::ldexp(x[d], m)));
    EXPECT_EQ(cells.size(), 1u << m) << "dimension " << d;
  }
  EXPECT_THROW(sobol_points(4, sobol_max_dimensions + 1), std::invalid_argument);
}

TEST(Sobol, IshigamiIndicesMatchAnalyticValues) {
  const IshigamiIndices exact = ishigami_analytic();
  // The formulas reproduce the published values (Saltelli et al. 2010, sec. 4).
  EXPECT_NEAR(exact.s1[0], 0.3139, 1e-4);
  EXPECT_NEAR(exact.s1[1], 0.4424, 1e-4);
  EXPECT_NEAR(exact.st[0], 0.5576, 1e-4);
  EXPECT_NEAR(exact.st[2], 0.2437, 1e-4);

  // Sample size: n_base = 2^13 = 8192, i.e. 8192 (3 + 2) = 40960 model runs (0.4 s). With the
  // shifted Sobol sequence (seed 2024) all six indices came out within 0.001 of the analytic
  // values, far inside the 0.02 tolerance, so a changed seed will not break the test.
  const std::size_t n_base = 8192;
  const SobolResult result = sobol(batch(ishigami), 3, n_base, 2024, 1000);
  ASSERT_EQ(result.per_observable.size(), 1u);
  EXPECT_EQ(result.evaluations, n_base * 5);
  EXPECT_EQ(result.sequence, "sobol");
  const SobolIndices& s = result.per_observable[0];
  const double tolerance = 0.02;  // the brief's accuracy requirement on every index
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(s.first_order[i], exact.s1[i], tolerance) << "S" << i + 1;
    EXPECT_NEAR(s.total[i], exact.st[i], tolerance) << "ST" << i + 1;
    // The 95 % bootstrap intervals contain the analytic values.
    EXPECT_LE(s.first_order_ci[i].low, exact.s1[i]) << "S" << i + 1;
    EXPECT_GE(s.first_order_ci[i].high, exact.s1[i]) << "S" << i + 1;
    EXPECT_LE(s.total_ci[i].low, exact.st[i]) << "ST" << i + 1;
    EXPECT_GE(s.total_ci[i].high, exact.st[i]) << "ST" << i + 1;
    // ...and are informative (a broken bootstrap giving [-inf, inf] or [0, 1] would pass the
    // containment checks alone). Resampling rows treats the Sobol points as independent, so
    // the intervals are Monte Carlo sized (widths 0.02-0.065 here) and conservative for QMC,
    // whose actual error is far smaller: they must be nonempty and narrower than 0.1.
    EXPECT_GT(s.first_order_ci[i].high - s.first_order_ci[i].low, 0);
    EXPECT_LT(s.first_order_ci[i].high - s.first_order_ci[i].low, 0.1);
    EXPECT_GT(s.total_ci[i].high - s.total_ci[i].low, 0);
    EXPECT_LT(s.total_ci[i].high - s.total_ci[i].low, 0.1);
  }
  // Analytic total variance a^2/8 + b pi^4/5 + b^2 pi^8/18 + 1/2 = 13.845; the QMC estimate
  // is within 1 % at this sample size.
  const double variance = ishigami_a * ishigami_a / 8 + ishigami_b * std::pow(pi, 4) / 5 +
                          ishigami_b * ishigami_b * std::pow(pi, 8) / 18 + 0.5;
  EXPECT_NEAR(s.variance, variance, 0.01 * variance);
  for (int i = 0; i < 3; ++i)
    std::printf("Ishigami n_base=%zu: S%d = %.4f [%.4f, %.4f] (exact %.4f), ST%d = %.4f [%.4f, %.4f] (exact %.4f)\n",
                n_base, i + 1, s.first_order[i], s.first_order_ci[i].low, s.first_order_ci[i].high,
                exact.s1[i], i + 1, s.total[i], s.total_ci[i].low, s.total_ci[i].high, exact.st[i]);
}

TEST(Sobol, PseudoRandomFallbackBeyondTheDirectionTable) {
  // k = 11 needs 22 dimensions: the seeded generator is used. y = u0 only, so S0 = ST0 = 1 and
  // the rest are 0; with n_base = 4096 the Monte Carlo error is about 1/sqrt(n) ~ 0.016 (3x margin).
  const SobolResult result = sobol(batch([](const Point& u) { return Point{u[0]}; }), 11, 4096, 3, 0);
  EXPECT_EQ(result.sequence, "mt19937_64");
  const SobolIndices& s = result.per_observable[0];
  EXPECT_NEAR(s.first_order[0], 1, 0.05);
  EXPECT_NEAR(s.total[0], 1, 0.05);
  for (std::size_t i = 1; i < 11; ++i) EXPECT_NEAR(s.total[i], 0, 1e-12);  // A and A_B^i agree exactly
  EXPECT_TRUE(std::isnan(s.first_order_ci[0].low));  // no bootstrap requested
}

TEST(Morris, LinearFunctionRanksParametersAndMuStarIsCoefficientTimesRange) {
  // y = sum c_i x_i with x_i = lo + (hi - lo) u_i: every elementary effect per unit range is
  // c_i (hi - lo), so mu = c_i (hi - lo), mu* = |c_i| (hi - lo) and sigma = 0 exactly
  // (up to rounding: 1e-9 relative).
  const double c[4] = {0.5, -3.0, 2.0, 0.1};
  const double lo = -2, hi = 3, range = hi - lo;
  auto linear = [&](const Point& u) {
    double y = 0;
    for (int i = 0; i < 4; ++i) y += c[i] * (lo + range * u[i]);
    return Point{y, -2 * y};
  };
  const MorrisResult result = morris(batch(linear), 4, 10, 4, 11);
  EXPECT_DOUBLE_EQ(result.delta_unit, 4.0 / 6.0);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(result.mu_star[i][0], std::abs(c[i]) * range, 1e-9 * range);
    EXPECT_NEAR(result.mu[i][0], c[i] * range, 1e-9 * range);
    EXPECT_NEAR(result.sigma[i][0], 0, 1e-9 * range);
    EXPECT_NEAR(result.mu[i][1], -2 * c[i] * range, 1e-9 * range);
  }
  EXPECT_EQ(rank_by_mu_star(result, 0), (std::vector<std::size_t>{1, 2, 0, 3}));
  EXPECT_THROW(morris(batch(linear), 4, 10, 5, 1), std::invalid_argument);  // odd p
}

TEST(Morris, InteractionShowsAsSigma) {
  // y = u0 u1: the effect of u0 depends on u1, so sigma > 0 for both; u2 has no effect.
  const MorrisResult result = morris(batch([](const Point& u) { return Point{u[0] * u[1]}; }), 3, 20, 4, 5);
  EXPECT_GT(result.sigma[0][0], 0.1);
  EXPECT_GT(result.sigma[1][0], 0.1);
  EXPECT_EQ(result.mu_star[2][0], 0);
}

TEST(Oat, QuadraticGivesExactDerivative) {
  // y = 1 + 2 u0 - 3 u1 + 4 u0^2 + 5 u0 u1 - u1^2: the central difference is exact for a
  // quadratic, dy/du0 = 2 + 8 u0 + 5 u1, dy/du1 = -3 + 5 u0 - 2 u1. Tolerance: rounding.
  auto quadratic = [](const Point& u) {
    return Point{1 + 2 * u[0] - 3 * u[1] + 4 * u[0] * u[0] + 5 * u[0] * u[1] - u[1] * u[1]};
  };
  // u1 = 0.95 with step 0.1 exercises the stencil shrinking at the face.
  const Point center{0.3, 0.95};
  const OatResult result = oat_derivatives(batch(quadratic), center, 0.1);
  EXPECT_NEAR(result.derivative[0][0], 2 + 8 * 0.3 + 5 * 0.95, 1e-9);
  EXPECT_NEAR(result.derivative[1][0], -3 + 5 * 0.3 - 2 * 0.95, 1e-9);
  EXPECT_NEAR(result.step_unit[1], 0.05, 1e-15);
  const double y0 = quadratic(center)[0];
  EXPECT_NEAR(result.relative[0][0], result.derivative[0][0] / y0, 1e-12);
}

TEST(GridSweep, FullFactorialVariesLastParameterFastest) {
  const auto result = grid_sweep(batch([](const Point& u) { return Point{u[0] + 10 * u[1]}; }),
                                 {even_axis(3), {0.25, 0.75}});
  ASSERT_EQ(result.unit_points.size(), 6u);
  EXPECT_EQ(result.unit_points[1], (Point{0.0, 0.75}));
  EXPECT_EQ(result.unit_points[5], (Point{1.0, 0.75}));
  EXPECT_DOUBLE_EQ(result.observables[3][0], 0.5 + 10 * 0.75);  // point (0.5, 0.75)
}

TEST(Writers, CsvAndJsonCarryTheTables) {
  const MorrisResult result =
      morris(batch([](const Point& u) { return Point{3 * u[0], u[1]}; }), 2, 4, 4, 1);
  const SensitivityLabels labels{{"shear_modulus", "restitution"}, {"peak_strain"}};
  std::ostringstream csv;
  write_csv(csv, result, labels);
  EXPECT_EQ(csv.str().substr(0, csv.str().find('\n')), "parameter,observable,mu,mu_star,sigma");
  // u0 moves by delta = 2/3, so the effect 3 is exact to rounding only: check the exact columns.
  EXPECT_NE(csv.str().find("shear_modulus,peak_strain,3,3,"), std::string::npos) << csv.str();
  EXPECT_NE(csv.str().find("restitution,y1,"), std::string::npos);  // unnamed observable
  const nlohmann::json j = as_json(result, labels);
  EXPECT_EQ(j["parameters"][1], "restitution");
  EXPECT_DOUBLE_EQ(j["mu_star"][0][0].get<double>(), 3);

  const SobolResult s = sobol(batch([](const Point& u) { return Point{u[0]}; }), 2, 64, 1, 10);
  std::ostringstream sobol_csv;
  write_csv(sobol_csv, s);
  EXPECT_EQ(sobol_csv.str().substr(0, sobol_csv.str().find('\n')),
            "parameter,observable,first_order,first_order_low,first_order_high,total,total_low,total_high");
  const nlohmann::json sobol_json = as_json(s);
  EXPECT_EQ(sobol_json["total"].size(), 2u);
  EXPECT_EQ(sobol_json["n_base"], 64);
  EXPECT_EQ(sobol_json["method"], "sobol_saltelli2010_jansen");
}
