// The regression search on a synthetic packing lottery: an oedometer-like curve whose every
// run draws a new seating offset and a new stiffness factor, as a bed filled by each candidate
// does (numerics/regression_search.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "numerics/least_squares.hpp"
#include "numerics/optimize.hpp"
#include "numerics/regression_search.hpp"

namespace graincal {
namespace {

// The model's curve on 40 grid points: the displacement goes as G^(-2/3), here exp(-2.146 u)
// on a log range of 25 (u the unit coordinate of G); the friction coordinate v tilts the
// curve's start (a friction-like, weaker response). Lab at (0.6, 0.4).
constexpr double kTrueG = 0.6, kTrueFriction = 0.4;
double curve(double u, double v, double t) {
  return std::exp(-2.146 * u) * std::pow(t, 1.5) * (1 + 0.6 * (v - 0.5) * (1 - t));
}

// Every run a new draw: a seating offset of sd 1.5 % of the peak and a stiffness factor of sd
// 3 % (the full-size packing scatter of peak travel in docs/results.md), plus 0.5 % per point.
struct Lottery {
  explicit Lottery(unsigned seed) : rng(seed) {}
  std::mt19937 rng;
  int runs = 0;
  std::vector<double> residuals(const std::vector<double>& x) {
    ++runs;
    std::normal_distribution<double> n01(0, 1);
    const double peak = std::exp(-2.146 * kTrueG);
    const double offset = 0.015 * peak * n01(rng), factor = 1 + 0.03 * n01(rng);
    std::vector<double> r;
    for (int j = 1; j <= 40; ++j) {
      const double t = j / 40.0;
      const double model = factor * curve(x[0], x[1], t) + offset + 0.005 * peak * n01(rng);
      r.push_back((model - curve(kTrueG, kTrueFriction, t)) / peak);
    }
    return r;
  }
  BatchResiduals batch() {
    return [this](const std::vector<std::vector<double>>& points) {
      std::vector<std::vector<double>> out;
      for (const auto& p : points) out.push_back(residuals(p));
      return out;
    };
  }
};

struct Errors {
  double rms_g = 0, rms_friction = 0;
};

// RMS errors of both coordinates over 40 lotteries (draw seeds 1-40) at a budget of 28.
template <class Search>
Errors over_forty_lotteries(const Search& search) {
  Errors e;
  for (unsigned draw = 1; draw <= 40; ++draw) {
    Lottery lab(draw);
    const auto x = search(lab.batch());
    e.rms_g += (x[0] - kTrueG) * (x[0] - kTrueG) / 40;
    e.rms_friction += (x[1] - kTrueFriction) * (x[1] - kTrueFriction) / 40;
  }
  e.rms_g = std::sqrt(e.rms_g);
  e.rms_friction = std::sqrt(e.rms_friction);
  return e;
}

TEST(RegressionSearch, FindsTheTruthThroughAPackingLotteryBetterThanDifferences) {
  const Errors regression = over_forty_lotteries([](const BatchResiduals& r) {
    return minimize_by_regression(r, {0.5, 0.55}, {}).best_unit_x;  // the default budget, 28
  });
  const Errors differences = over_forty_lotteries([](const BatchResiduals& r) {
    LeastSquaresSettings ls;
    ls.max_evaluations = 28;
    return minimize_least_squares(r, {0.5, 0.55}, ls).best_unit_x;
  });
  // The bar on this range: G within 5 % is 0.015 of a log range of 25, mu_s within
  // 0.05 of [0.1, 1] is 0.055. An RMS error of half the G bar puts about 95 % of fits inside
  // it; the friction response is weak here (a tilt of the curve's start, the size of one
  // run's stiffness scatter), so its RMS is held to the bar itself. Measured: 0.0035 and 0.038,
  // least squares on the same lotteries 0.0115 and 0.157.
  EXPECT_LT(regression.rms_g, 0.0075);
  EXPECT_LT(regression.rms_friction, 0.055);
  // What the search is for: differences of two runs measure the lottery, the regression
  // averages it. At most 0.6 of least squares' errors on the same draws.
  EXPECT_LT(regression.rms_g, 0.6 * differences.rms_g);
  EXPECT_LT(regression.rms_friction, 0.6 * differences.rms_friction);
}

TEST(RegressionSearch, StopsAtTheToleranceWithoutNoise) {
  // Without noise the linear model is exact up to curvature: the centre settles and the
  // search ends before its budget, on the truth within the curvature's bias (0.2 % in G).
  struct Exact {
    int runs = 0;
  } exact;
  const BatchResiduals residuals = [&](const std::vector<std::vector<double>>& points) {
    std::vector<std::vector<double>> out;
    for (const auto& x : points) {
      ++exact.runs;
      std::vector<double> r;
      for (int j = 1; j <= 40; ++j) r.push_back(curve(x[0], x[1], j / 40.0) - curve(kTrueG, kTrueFriction, j / 40.0));
      out.push_back(r);
    }
    return out;
  };
  RegressionSearchSettings settings;
  settings.max_evaluations = 200;
  const auto result = minimize_by_regression(residuals, {0.3, 0.8}, settings);
  EXPECT_EQ(result.stop_reason, "step below tolerance");
  EXPECT_LT(result.evaluations, 200);
  EXPECT_NEAR(result.best_unit_x[0], kTrueG, 2e-3);
  EXPECT_NEAR(result.best_unit_x[1], kTrueFriction, 2e-3);
}

TEST(RegressionSearch, AFailedRunIsSkippedNotFatal) {
  // Every third run fails (an empty vector): the search goes on with the others.
  Lottery lab(3);
  int calls = 0;
  const BatchResiduals residuals = [&](const std::vector<std::vector<double>>& points) {
    std::vector<std::vector<double>> out;
    for (const auto& p : points) out.push_back(++calls % 3 == 0 ? std::vector<double>{} : lab.residuals(p));
    return out;
  };
  const auto result = minimize_by_regression(residuals, {0.5, 0.55}, {});
  EXPECT_EQ(result.evaluations, 28);
  EXPECT_NEAR(result.best_unit_x[0], kTrueG, 0.03);
}

TEST(RegressionSearch, OptimizeDispatchesTheRegressionByName) {
  Lottery lab(5);
  OptimizerSettings settings;
  settings.algorithm = "regression";
  settings.max_evaluations = 12;
  const auto result = optimize({lab.batch(), nullptr}, {0.5, 0.55}, settings);
  EXPECT_TRUE(result.polished);
  EXPECT_EQ(result.evaluations, 12);
  EXPECT_EQ(lab.runs, 12);
}

TEST(RegressionSearch, ABudgetOfOneRunsTheStart) {
  Lottery lab(7);
  RegressionSearchSettings settings;
  settings.max_evaluations = 1;
  const auto result = minimize_by_regression(lab.batch(), {0.5, 0.55}, settings);
  ASSERT_EQ(result.evaluations, 1);
  EXPECT_EQ(result.best_unit_x, (std::vector<double>{0.5, 0.55}));
  EXPECT_FALSE(result.polished);
}

}  // namespace
}  // namespace graincal
