// numerics/statistics on sequences whose answers are known by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>

#include "numerics/statistics.hpp"

using namespace graincal;

TEST(DiagnosisStats, DurbinWatsonOnKnownSequences) {
  // Constant: no differences, d = 0 (perfect positive correlation).
  EXPECT_DOUBLE_EQ(durbin_watson({1, 1, 1, 1}), 0.0);
  // Alternating +-1: each difference is 2, d = 3 * 4 / 4 = 3.
  EXPECT_DOUBLE_EQ(durbin_watson({1, -1, 1, -1}), 3.0);
  // {1, 2, 3}: differences 1, 1 -> 2; sum of squares 14; d = 2/14.
  EXPECT_DOUBLE_EQ(durbin_watson({1, 2, 3}), 2.0 / 14.0);
  EXPECT_TRUE(std::isnan(durbin_watson({0, 0, 0})));
}

TEST(DiagnosisStats, RunsTestExactProbabilitiesByHand) {
  // +++++----- : 2 runs, n1 = n2 = 5. P(R = 2) = 2 C(4,0) C(4,0) / C(10,5) = 2 / 252.
  const RunsTest two = runs_test({1, 2, 3, 4, 5, -1, -2, -3, -4, -5});
  EXPECT_EQ(two.runs, 2u);
  EXPECT_EQ(two.positives, 5u);
  EXPECT_EQ(two.negatives, 5u);
  EXPECT_NEAR(two.p_value, 2.0 / 252.0, 1e-12);
  // ++++---- -+ ... with 3 runs: P(R <= 3) = (2 + C(4,0)C(4,1) + C(4,1)C(4,0)) / 252 = 10 / 252.
  const RunsTest three = runs_test({1, 1, 1, 1, -1, -1, -1, -1, -1, 1});
  EXPECT_EQ(three.runs, 3u);
  EXPECT_NEAR(three.p_value, 10.0 / 252.0, 1e-12);
  // Alternating: the maximum number of runs, P(R <= 10) = 1.
  const RunsTest alternating = runs_test({1, -1, 1, -1, 1, -1, 1, -1, 1, -1});
  EXPECT_EQ(alternating.runs, 10u);
  EXPECT_NEAR(alternating.p_value, 1.0, 1e-12);
  // One sign only: the test conditions on the counts and cannot see anything.
  EXPECT_DOUBLE_EQ(runs_test({1, 2, 3}).p_value, 1.0);
  // Zeros are dropped: {+, 0, -} is 2 runs of one each, P(R <= 2) = 1 for n1 = n2 = 1.
  EXPECT_EQ(runs_test({1, 0, -1}).runs, 2u);
}

TEST(DiagnosisStats, RunsTestAgainstCorrelatedNoise) {
  // +++++----- (1 change in 9 pairs) against noise of rho = 0.8: q = arccos(0.8) / pi = 0.2048,
  // P(changes <= 1) = (1 - q)^9 + 9 q (1 - q)^8 = 0.5219, where the independent test gives 2 / 252.
  const std::vector<double> two{1, 2, 3, 4, 5, -1, -2, -3, -4, -5};
  const double q = std::acos(0.8) / std::numbers::pi;
  EXPECT_NEAR(runs_test(two, 0.8).p_value, std::pow(1 - q, 9) + 9 * q * std::pow(1 - q, 8), 1e-12);
  EXPECT_EQ(runs_test(two, 0.8).runs, 2u);
  EXPECT_DOUBLE_EQ(runs_test(two, 0.0).p_value, runs_test(two).p_value);
  EXPECT_DOUBLE_EQ(runs_test({1, 2, 3}, 0.8).p_value, 1.0);  // one sign: nothing to see
  // Its false-alarm rate on AR(1) noise, e_t = rho e_{t-1} + sqrt(1 - rho^2) w_t, 11 points (an
  // unloading tail): at level 0.01 the independent test flags 3.6 %, 7.9 % and 6.6 % of the
  // series at rho = 0.5, 0.8, 0.95 (20000 series each, printed); the correlated one must stay
  // near its level. The sign process of AR(1) noise is not Markov, so the binomial is an
  // approximation, bounded here by 3 x the level (measured: no false alarm at all; with 10
  // pairs and q <= 1/3 even no change at all has P = (1 - q)^10 >= 0.017: a correlated
  // 11-point stretch carries little evidence of structure by its signs). The independent test's
  // rate at rho = 0.8 must exceed 5 x the level, or this test shows nothing.
  std::mt19937 rng(2026);
  std::normal_distribution<double> w;
  for (double rho : {0.5, 0.8, 0.95}) {
    int adjusted = 0, independent = 0;
    const int series = 20000;
    for (int k = 0; k < series; ++k) {
      std::vector<double> e{w(rng)};
      for (int t = 1; t < 11; ++t) e.push_back(rho * e.back() + std::sqrt(1 - rho * rho) * w(rng));
      adjusted += runs_test(e, rho).p_value < 0.01;
      independent += runs_test(e).p_value < 0.01;
    }
    EXPECT_LT(adjusted, 3 * 0.01 * series) << "rho " << rho;
    if (rho == 0.8) {
      EXPECT_GT(independent, 5 * 0.01 * series);
    }
    std::cout << "rho " << rho << ": false alarms " << adjusted << " (correlated test), " << independent
              << " (independent test) of " << series << "\n";
  }
}

TEST(DiagnosisStats, Lag1AutocorrelationRespectsBlocks) {
  // {1, 1, -1, -1}: sum e_t e_{t-1} = 1 - 1 + 1 = 1, sum e^2 = 4 -> 0.25.
  EXPECT_DOUBLE_EQ(lag1_autocorrelation({1, 1, -1, -1}), 0.25);
  // A block boundary at 2 drops the pair (1, -1): (1 + 1) / 4 = 0.5.
  EXPECT_DOUBLE_EQ(lag1_autocorrelation({1, 1, -1, -1}, {2}), 0.5);
}

TEST(DiagnosisStats, EffectiveSampleSizeAndInformationCriteriaByHand) {
  // n_eff = 100 (1 - 0.5) / (1 + 0.5) = 33.33...
  EXPECT_NEAR(effective_sample_size(100, 0.5), 100.0 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(effective_sample_size(50, 0.0), 50.0);
  // rss = 2, n = 10, k = 2: AICc = 10 ln(0.2) + 4 + 2*2*3/7 = -16.0944 + 4 + 1.7143 = -10.3801.
  EXPECT_NEAR(aicc(2, 10, 2), 10 * std::log(0.2) + 4 + 12.0 / 7.0, 1e-12);
  EXPECT_NEAR(aicc(2, 10, 2), -10.3801, 1e-4);
  // BIC = 10 ln(0.2) + 2 ln 10 = -16.0944 + 4.6052 = -11.4892.
  EXPECT_NEAR(bic(2, 10, 2), -11.4892, 1e-4);
  // Fractional n (an effective sample size) is allowed; n <= k + 1 has no AICc.
  EXPECT_NEAR(aicc(1, 7.5, 1), 7.5 * std::log(1 / 7.5) + 2 + 4 / 5.5, 1e-12);
  EXPECT_TRUE(std::isinf(aicc(1, 3, 2)));
}

TEST(DiagnosisStats, ChiSquareUpperTailMatchesClosedForms) {
  // dof 2: Q = exp(-x/2). dof 1: Q = erfc(sqrt(x/2)). Both branches (series, fraction).
  for (double x : {0.5, 2.0, 7.0, 30.0}) {
    EXPECT_NEAR(chi_square_upper_tail(x, 2), std::exp(-x / 2), 1e-12) << x;
    EXPECT_NEAR(chi_square_upper_tail(x, 1), std::erfc(std::sqrt(x / 2)), 1e-12) << x;
  }
  // Tabulated 5 % point of chi-square with 10 dof: 18.307.
  EXPECT_NEAR(chi_square_upper_tail(18.307, 10), 0.05, 1e-4);
}

TEST(DiagnosisStats, FUpperTailMatchesTablesAndTheChiSquareLimit) {
  // Tabulated 5 % points of F (Abramowitz & Stegun, Table 26.9): F(1, 7) 5.59, F(5, 10) 3.33,
  // F(1, 11) 4.84; 1 % point of F(1, 7): 12.25. Table values have 3-4 digits: 2e-4 on p.
  EXPECT_NEAR(f_upper_tail(5.59, 1, 7), 0.05, 2e-4);
  EXPECT_NEAR(f_upper_tail(3.33, 5, 10), 0.05, 2e-4);
  EXPECT_NEAR(f_upper_tail(4.84, 1, 11), 0.05, 2e-4);
  EXPECT_NEAR(f_upper_tail(12.25, 1, 7), 0.01, 2e-4);
  // Infinite denominator degrees of freedom: the chi-square of n x with n dof, exactly.
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_DOUBLE_EQ(f_upper_tail(2.0, 3, inf), chi_square_upper_tail(6.0, 3));
  // And a large finite one converges to it (F(3, 1e6) against chi-square: within 1e-4).
  EXPECT_NEAR(f_upper_tail(2.0, 3, 1e6), chi_square_upper_tail(6.0, 3), 1e-4);
  EXPECT_DOUBLE_EQ(f_upper_tail(0.0, 3, 7), 1.0);
}

TEST(DiagnosisStats, LotteryPValueByHand) {
  // Log objectives 0, 1, 2: mean 1, s = 1. At objective e^-1 the predictive t is
  // (-1 - 1) / sqrt(1 + 1/3) = -sqrt(3), and Student's t with 2 degrees of freedom has the
  // closed-form cdf 1/2 + t / (2 sqrt(2 + t^2)) = 1/2 - sqrt(3) / (2 sqrt(5)) = 0.1127017.
  const std::vector<double> lottery{1.0, std::exp(1.0), std::exp(2.0)};
  const double one = 0.5 - std::sqrt(3.0) / (2 * std::sqrt(5.0));
  EXPECT_NEAR(lottery_p_value(lottery, std::exp(-1.0), 1), one, 1e-9);
  // The best of 10 fills: 1 - (1 - F)^10 = 0.6975.
  EXPECT_NEAR(lottery_p_value(lottery, std::exp(-1.0), 10), 1 - std::pow(1 - one, 10), 1e-9);
  // Three fills leave heavy tails (t with 2 degrees of freedom): far below all of them the best
  // of 30 still has p ~ 0.04. Twelve fills spread over log -1.5..1.5 (s = 1.08) put an
  // objective e^-8 out of reach of 30 draws.
  EXPECT_GT(lottery_p_value(lottery, std::exp(-20.0), 30), 0.01);
  std::vector<double> twelve;
  for (int i = 0; i < 12; ++i) twelve.push_back(std::exp(-1.5 + 3.0 * i / 11));
  EXPECT_LT(lottery_p_value(twelve, std::exp(-8.0), 30), 0.01);
  EXPECT_GT(lottery_p_value(twelve, std::exp(-2.0), 30), 0.5);
  EXPECT_TRUE(std::isnan(lottery_p_value({1.0, 2.0}, 0.5, 10)));  // two fills give no spread
}
