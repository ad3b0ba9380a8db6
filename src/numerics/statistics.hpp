#pragma once
// Sample statistics, residual statistics for telling structured misfit from noise, and
// information criteria.
#include <cstddef>
#include <vector>

namespace graincal {

// The sample mean, summed as x_i / n, and the sample standard deviation (n - 1) about it,
// two-pass; the deviation is NaN for fewer than two values.
struct MeanAndDeviation {
  double mean = 0;
  double standard_deviation = 0;
};
MeanAndDeviation mean_and_deviation(const std::vector<double>& values);

// Least-squares slope of y on x over the samples [first, last); NaN for fewer than two or
// when x does not vary.
double least_squares_slope(const std::vector<double>& x, const std::vector<double>& y, std::size_t first,
                           std::size_t last);

// The standard normal quantile: P(Z <= x) = probability (Boost.Math).
double normal_quantile(double probability);

// Welch's two-sided t-test of equal means for two samples of unequal variance (Welch 1947,
// Biometrika 34:28; Satterthwaite's degrees of freedom): the p-value. Two samples without
// spread give 1 for equal means and 0 otherwise; NaN with fewer than two values in either.
double welch_t_test_p_value(const std::vector<double>& a, const std::vector<double>& b);

// The equivalence test of the same two samples (Schuirmann's two one-sided tests, 1987,
// J. Pharmacokinet. Biopharm. 15:657, with Welch's standard error and degrees of freedom): the
// p-value of "the means differ by margin or more"; below a level alpha the means agree within
// +-margin (the 1 - 2 alpha confidence interval of the difference lies inside it). NaN with
// fewer than two values in either; without spread 0 inside the margin and 1 outside.
double welch_equivalence_p_value(const std::vector<double>& a, const std::vector<double>& b, double margin);

// Durbin-Watson statistic d = sum_{t>=2} (e_t - e_{t-1})^2 / sum_t e_t^2
// (Durbin & Watson 1950, Biometrika 37:409). d ~ 2 for uncorrelated residuals, -> 0 for
// positive lag-1 autocorrelation (d ~ 2 (1 - rho1)), -> 4 for negative. NaN if all zero.
double durbin_watson(const std::vector<double>& residuals);

struct RunsTest {
  std::size_t runs = 0;
  std::size_t positives = 0;
  std::size_t negatives = 0;
  // One-sided p = P(R <= runs) under random order of the given signs: few runs mean
  // structure. Exact distribution (Wald & Wolfowitz 1940, Ann. Math. Stat. 11:147;
  // the run-count formula of Swed & Eisenhart 1943). 1 when only one sign is present
  // (the test conditions on the sign counts and then cannot see anything).
  double p_value = 1;
};

// Runs of equal sign in the residual sequence; exact zeros are dropped.
RunsTest runs_test(const std::vector<double>& residuals);

// The runs test against noise that is itself correlated from point to point with lag-1
// correlation noise_rho1 > 0 (a DEM curve's chaos shifts a stretch of a branch, not one
// point): two neighbours of a zero-mean bivariate normal with correlation rho differ in sign
// with probability q = arccos(rho) / pi (Sheppard 1899, Phil. Trans. A 192:101), and the
// n - 1 sign changes are taken as Binomial(n - 1, q); p = P(changes <= observed). Perturbed
// DEM runs correlate at rho ~ 0.8 along a branch (docs/decisions/0002-dem-diagnosis-profile.md).
// noise_rho1 <= 0: the exact test above.
RunsTest runs_test(const std::vector<double>& residuals, double noise_rho1);

// Lag-1 autocorrelation rho1 = sum e_t e_{t-1} / sum e_t^2, summed within blocks only
// (block_starts: indices where a new independent sequence begins; 0 is implied).
double lag1_autocorrelation(const std::vector<double>& residuals,
                            const std::vector<std::size_t>& block_starts = {});

// Effective sample size of an AR(1)-correlated sequence: n_eff = n (1 - rho1) / (1 + rho1)
// (the variance-inflation factor of the mean of an AR(1) series; e.g. Bayley & Hammersley
// 1946, J. R. Stat. Soc. Suppl. 8:184). rho1 is used as given.
double effective_sample_size(double n, double rho1);

// Gaussian-likelihood criteria on residual sum of squares `rss` over n points with k
// fitted parameters, the error variance profiled out (rss / n):
// AIC = n ln(rss/n) + 2k; AICc = AIC + 2k(k+1)/(n-k-1) (Hurvich & Tsai 1989, Biometrika
// 76:297; +infinity when n <= k+1); BIC = n ln(rss/n) + k ln n (Schwarz 1978, Ann. Stat. 6:461).
// n may be fractional (an effective sample size).
double aicc(double rss, double n, std::size_t k);
double bic(double rss, double n, std::size_t k);

// The packing lottery's p-value: the chance that the best of `draws` new fills, without any
// effect, scores at or below `objective`, given the objectives `lottery` of m >= 3 fills. Each
// fill's log objective is taken as normal with the sample's mean and standard deviation; a new
// draw is then Student-t with m - 1 degrees of freedom about that mean, scaled by
// s sqrt(1 + 1/m) (the prediction interval of a normal sample), so that F = P(one fill <= objective)
// and p = 1 - (1 - F)^draws. NaN with fewer than 3 fills.
double lottery_p_value(const std::vector<double>& lottery, double objective, double draws);

}  // namespace graincal

namespace graincal {

// Upper tail of the chi-square distribution with `dof` degrees of freedom at x:
// Q(dof/2, x/2), the regularized upper incomplete gamma function (series and continued
// fraction as in Press et al., Numerical Recipes, 3rd ed., 2007, section 6.2).
double chi_square_upper_tail(double x, double dof);

// Upper tail of Fisher's F distribution with (dof1, dof2) degrees of freedom at x (Boost.Math):
// the test of a mean square sum (value / band)^2 / n whose band was itself estimated with
// dof2 degrees of freedom. dof2 = infinity gives chi_square_upper_tail(n x, n).
double f_upper_tail(double x, double dof1, double dof2);

}  // namespace graincal
