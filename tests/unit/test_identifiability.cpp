#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <nlohmann/json.hpp>

#include "analysis/identifiability.hpp"
#include "numerics/optimizer.hpp"

using namespace graincal;

namespace {

// Six residuals; parameter 1 moves them almost exactly like parameter 0 (differing by a
// +-0.01 alternation), parameter 2 not at all. Residual standard deviation 0.05.
Eigen::MatrixXd degenerate_jacobian() {
  Eigen::MatrixXd j(6, 3);
  const double a[6] = {1, 0.5, 2, 1, 0.3, 1.5};
  for (int r = 0; r < 6; ++r) {
    j(r, 0) = a[r];
    j(r, 1) = a[r] + (r % 2 == 0 ? 0.01 : -0.01);
    j(r, 2) = 0;
  }
  return j;
}

}  // namespace

TEST(Identifiability, ZeroSensitivityParameterIsFlaggedAndCorrelatedPairIsFound) {
  const Eigen::MatrixXd j = degenerate_jacobian();
  const Eigen::VectorXd variance = Eigen::VectorXd::Constant(6, 0.05 * 0.05);
  const IdentifiabilityResult r = analyse_identifiability_diagonal(j, variance);

  // F = J^T Sigma^-1 J, checked against the direct product (rounding tolerance).
  const Eigen::MatrixXd expected = j.transpose() * j / (0.05 * 0.05);
  EXPECT_LT((r.fisher - expected).norm(), 1e-9 * expected.norm());
  EXPECT_EQ(r.fisher_rank, 2);
  EXPECT_TRUE(std::isinf(r.condition_number));
  EXPECT_NEAR(r.eigenvalues(0), 0, 1e-9);

  // Parameter 2: no information at all.
  EXPECT_TRUE(std::isinf(r.standard_error(2)));
  EXPECT_FALSE(r.parameters[2].identifiable);
  EXPECT_TRUE(r.parameters[2].weak_direction);
  EXPECT_TRUE(r.parameters[2].wide_interval);

  // Parameters 0 and 1 trade off: their estimates are anticorrelated with |rho| near 1.
  // Direction (1,-1)/sqrt2 has J v of norm sqrt(6) 0.01 / sqrt2, lambda = 0.12, half-width
  // 1.96 / sqrt(0.12) = 5.7 unit ranges, so both are flagged as well.
  EXPECT_LT(r.correlation(0, 1), -0.99);
  EXPECT_NEAR(r.correlation(0, 0), 1, 1e-12);
  EXPECT_TRUE(std::isnan(r.correlation(0, 2)));
  EXPECT_FALSE(r.parameters[0].identifiable);
  EXPECT_FALSE(r.parameters[1].identifiable);
  EXPECT_TRUE(r.parameters[0].weak_direction);

  const nlohmann::json json = as_json(r, {"static_friction", "rolling_friction", "restitution"});
  EXPECT_EQ(json["parameters"][2]["identifiable"], false);
  EXPECT_NE(json["parameters"][2]["suggested_test"].get<std::string>().find("drop"), std::string::npos);
}

TEST(Identifiability, WellPosedProblemIsNotFlagged) {
  // Orthogonal columns of norm 10 and 5 with noise 0.05: se = 0.005 and 0.01 unit ranges.
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(4, 2);
  j(0, 0) = 6;
  j(1, 0) = 8;
  j(2, 1) = 3;
  j(3, 1) = 4;
  const IdentifiabilityResult r = analyse_identifiability_diagonal(j, Eigen::VectorXd::Constant(4, 0.0025));
  EXPECT_NEAR(r.standard_error(0), 0.005, 1e-12);
  EXPECT_NEAR(r.standard_error(1), 0.01, 1e-12);
  EXPECT_NEAR(r.condition_number, 4, 1e-9);  // (10/5)^2
  EXPECT_LT((r.covariance - r.fisher.inverse()).norm(), 1e-12 * r.covariance.norm());
  EXPECT_NEAR(r.correlation(0, 1), 0, 1e-12);
  for (const auto& p : r.parameters) EXPECT_TRUE(p.identifiable) << p.reason;
}

TEST(Identifiability, WeakButNonzeroSensitivityGivesAWideInterval) {
  // Column 1 has norm 0.05: se = 0.05 / 0.05 = 1, half-width 1.96 > 0.25 of a unit range.
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(2, 2);
  j(0, 0) = 10;
  j(1, 1) = 0.05;
  const IdentifiabilityResult r = analyse_identifiability_diagonal(j, Eigen::VectorXd::Constant(2, 0.0025));
  EXPECT_NEAR(r.standard_error(1), 1, 1e-12);
  EXPECT_TRUE(r.parameters[1].wide_interval);
  EXPECT_TRUE(r.parameters[0].identifiable);
  // In log coordinates spanning four decades, the same half-width 1.96 is below
  // 0.25 ln(1e4) = 2.30: not wide.
  IdentifiabilitySettings log_range;
  log_range.bounds_range = {1, std::log(1e4)};
  EXPECT_FALSE(analyse_identifiability_diagonal(j, Eigen::VectorXd::Constant(2, 0.0025), log_range).parameters[1].wide_interval);
}

TEST(Identifiability, RankDeficientCovarianceUsesThePseudoInverse) {
  // Sigma from two seeds' worth of scatter on four residuals: rank 2.
  Eigen::MatrixXd s(4, 2);
  s << 0.1, 0.0, 0.05, 0.02, 0.0, 0.1, 0.03, -0.04;
  const Eigen::MatrixXd sigma = s * s.transpose();
  Eigen::MatrixXd j(4, 2);
  j << 1, 0, 0.5, 1, 2, 0.3, 0, 1;
  const IdentifiabilityResult r = analyse_identifiability(j, sigma);
  EXPECT_EQ(r.covariance_rank, 2);
  const Eigen::MatrixXd pinv = sigma.completeOrthogonalDecomposition().pseudoInverse();
  const Eigen::MatrixXd expected = j.transpose() * pinv * j;
  EXPECT_LT((r.fisher - expected).norm(), 1e-8 * expected.norm());
}

TEST(ProfileLikelihood, ReoptimisedProfileGivesTheMarginalInterval) {
  // chi2 = ((u0 - 0.4)/0.05)^2 + ((u1 - u0 - 0.1)/0.02)^2. Re-optimising u1 leaves
  // ((u0 - 0.4)/0.05)^2: interval 0.4 +- 0.05 sqrt(3.841) = 0.4 +- 0.0980. Holding u1 = 0.5
  // adds (u0 - 0.4)^2 / 0.02^2: 0.4 +- sqrt(3.841 / (400 + 2500)) = 0.4 +- 0.0364.
  // Tolerance 1e-3: linear interpolation on a 0.01 grid errs by h^2 / (8 d) < 4e-4.
  const ScalarObjective chi2 = [](const std::vector<double>& u) {
    return std::pow((u[0] - 0.4) / 0.05, 2) + std::pow((u[1] - u[0] - 0.1) / 0.02, 2);
  };
  std::vector<double> grid;
  for (int i = 0; i <= 100; ++i) grid.push_back(i / 100.0);
  const std::vector<double> best{0.4, 0.5};

  OptimizerSettings settings;
  settings.max_evaluations = 200;
  settings.relative_x_tolerance = 1e-8;
  settings.relative_f_tolerance = 1e-10;
  const InnerOptimizer inner = [&](const ScalarObjective& f, const std::vector<double>& x0) {
    return minimize(f, x0, settings);
  };
  const ProfileLikelihood profiled = profile_likelihood(chi2, best, 0, grid, inner);
  const double wide = 0.05 * std::sqrt(chi2_1dof_95);
  EXPECT_TRUE(profiled.lower_found && profiled.upper_found);
  EXPECT_NEAR(profiled.lower, 0.4 - wide, 1e-3);
  EXPECT_NEAR(profiled.upper, 0.4 + wide, 1e-3);
  EXPECT_NEAR(profiled.unit_x[60][1], 0.7, 1e-3);  // u1 follows u0 + 0.1

  const ProfileLikelihood fixed = profile_likelihood(chi2, best, 0, grid);
  const double narrow = std::sqrt(chi2_1dof_95 / (400 + 2500));
  EXPECT_NEAR(fixed.lower, 0.4 - narrow, 1e-3);
  EXPECT_NEAR(fixed.upper, 0.4 + narrow, 1e-3);
  EXPECT_DOUBLE_EQ(fixed.unit_x[0][1], 0.5);
}

TEST(ProfileLikelihood, FlatParameterHasNoClosedInterval) {
  const ScalarObjective chi2 = [](const std::vector<double>& u) { return std::pow((u[0] - 0.5) / 0.1, 2); };
  const ProfileLikelihood p = profile_likelihood(chi2, {0.5, 0.3}, 1, {1.0, 0.0, 0.5});
  EXPECT_EQ(p.grid, (std::vector<double>{0.0, 0.3, 0.5, 1.0}));  // sorted, with the best point's value
  EXPECT_FALSE(p.lower_found);
  EXPECT_FALSE(p.upper_found);
  EXPECT_DOUBLE_EQ(p.lower, 0.0);
  EXPECT_DOUBLE_EQ(p.upper, 1.0);
}

TEST(ProfileLikelihood, AnOptimumBetweenCoarseGridPointsStaysInsideItsInterval) {
  // chi2 = ((u - 0.6) / 0.01)^2 on the 5-point grid of a sensitivity run: every grid value is
  // far outside the 95 % region (chi2 >= 100), so only the best point itself is inside.
  const ScalarObjective chi2 = [](const std::vector<double>& u) { return std::pow((u[0] - 0.6) / 0.01, 2); };
  const ProfileLikelihood p = profile_likelihood(chi2, {0.6}, 0, {0.0, 0.25, 0.5, 0.75, 1.0});
  EXPECT_TRUE(p.lower_found && p.upper_found);
  EXPECT_LT(p.lower, 0.6);
  EXPECT_GT(p.lower, 0.5);
  EXPECT_GT(p.upper, 0.6);
  EXPECT_LT(p.upper, 0.75);
}

namespace {

// Replicate Jacobians of 50 residuals (Sigma = 0.1^2 I): column 0 a real response of 1 per
// residual, column 1 no response at all, only noise N(0, 0.5^2) per replicate, as a
// parameter that merely scrambles a chaotic packing gives.
std::vector<Eigen::MatrixXd> noisy_replicate_jacobians(std::mt19937& rng, int replicates) {
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<Eigen::MatrixXd> out;
  for (int s = 0; s < replicates; ++s) {
    Eigen::MatrixXd j(50, 2);
    for (int i = 0; i < 50; ++i) {
      j(i, 0) = 1.0 + noise(rng);
      j(i, 1) = noise(rng);
    }
    out.push_back(j);
  }
  return out;
}

Eigen::MatrixXd mean_of(const std::vector<Eigen::MatrixXd>& js) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(js.front().rows(), js.front().cols());
  for (const auto& j : js) m += j / static_cast<double>(js.size());
  return m;
}

}  // namespace

TEST(Identifiability, DifferenceNoiseIsRemovedFromTheFisherInformation) {
  // E[noise part of J^T S J] for column 1: 50 residuals * 100 (1/sigma^2) * 0.25 / 8 = 156.25.
  // One estimate has a relative sd of sqrt(2 / (7 * 50)) = 0.076; the mean of 400 estimates
  // 0.0038, so 2 % is five standard deviations.
  std::mt19937 rng(20261215);
  const Eigen::MatrixXd sigma = 0.01 * Eigen::MatrixXd::Identity(50, 50);
  double mean_noise = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const auto js = noisy_replicate_jacobians(rng, 8);
    mean_noise += analyse_identifiability(mean_of(js), js, sigma).fisher_noise(1, 1) / 400;
  }
  EXPECT_NEAR(mean_noise / 156.25, 1.0, 0.02);
}

TEST(Identifiability, AParameterThatOnlyScramblesThePackingIsFlagged) {
  std::mt19937 rng(7);
  const Eigen::MatrixXd sigma = 0.01 * Eigen::MatrixXd::Identity(50, 50);
  const auto js = noisy_replicate_jacobians(rng, 8);
  const Eigen::MatrixXd j = mean_of(js);
  // Raw J^T S J gives column 1 about 156 of information: a 95 % half-width of 0.16 of its
  // range, pinned, though the parameter moves nothing.
  const IdentifiabilityResult raw = analyse_identifiability(j, sigma);
  EXPECT_TRUE(raw.parameters[1].identifiable);
  const IdentifiabilityResult corrected = analyse_identifiability(j, js, sigma);
  EXPECT_TRUE(corrected.parameters[0].identifiable);  // 5000 of information, noise 156
  EXPECT_FALSE(corrected.parameters[1].identifiable);
  EXPECT_GT(corrected.parameters[1].difference_noise_share, 0.5);
  EXPECT_NE(corrected.parameters[1].reason.find("packing noise"), std::string::npos);
  EXPECT_THROW(analyse_identifiability(j, {js[0], Eigen::MatrixXd(3, 2)}, sigma), std::invalid_argument);
}

TEST(SuggestExtraTest, NamesTheTestThatPinsEachParameter) {
  EXPECT_NE(suggest_extra_test("restitution")->find("drop"), std::string::npos);
  EXPECT_NE(suggest_extra_test("particle_wall.c_r")->find("drop"), std::string::npos);
  EXPECT_NE(suggest_extra_test("rolling_friction")->find("angle of repose"), std::string::npos);
  EXPECT_NE(suggest_extra_test("mu_r")->find("angle of repose"), std::string::npos);
  EXPECT_NE(suggest_extra_test("pp.static_friction")->find("shear box"), std::string::npos);
  EXPECT_NE(suggest_extra_test("mu_s")->find("shear box"), std::string::npos);
  EXPECT_NE(suggest_extra_test("shear_modulus_pa")->find("single-grain compression"), std::string::npos);
  EXPECT_NE(suggest_extra_test("G")->find("single-grain compression"), std::string::npos);
  EXPECT_FALSE(suggest_extra_test("poisson_ratio").has_value());
}
