#pragma once
// "Where": residuals (simulation - measurement) split by test, curve segment and observable,
// each compared with the seed-scatter band, with Durbin-Watson and runs tests per segment.
// Assumption: under "packing noise only" the residuals are independent from point to point
// with the band as standard deviation (true of the fake's synthetic data). A real DEM band
// from a few seeds is correlated along the curve (one packing shifts the whole branch); with
// single-seed predictions the runs test would then flag that correlation as structure, so a
// real model should compare the seed-mean prediction and pass the seed standard deviation.
#include <string>
#include <vector>

#include "diagnosis/curves.hpp"

namespace graincal::diagnosis {

struct SegmentSettings {
  double seating_fraction = 0.1;           // first 10 % of the loading force range
  double early_late_split = 0.55;          // early / late virgin loading, fraction of the range
  double first_unloading_fraction = kFirstUnloadingFraction;  // top 30 % of the unloading drop
  double family_alpha = 0.05;              // per family of tests (band, runs), Bonferroni-split
  double min_band_fraction = 1e-3;         // band floor: 0.1 % of peak displacement / of a value
  double observable_weight = 1.0;          // weight of an observable's relative residual
  // ...times min(max_observable_noise_weight, (median curve band / its band)^2, the test's
  // number of curve points) (see compute_residuals).
  bool weigh_observables_by_noise = false;
  // 1: a precise observable weighs as one curve point. Above 1 it weighs by its band like a
  // Gaussian likelihood, up to its test's whole curve (docs/decisions/0002-dem-diagnosis-profile.md).
  double max_observable_noise_weight = 1.0;
};

// One residual. Curve residuals are normalised by the measured peak displacement of their
// test; observable residuals by the measured value. `band` is the combined seed-scatter
// standard deviation (prediction and measurement in quadrature), normalised the same way.
struct ResidualEntry {
  std::size_t test = 0;
  std::string test_name;
  bool is_curve = true;
  bool unloading = false;  // branch (observables: the branch they describe)
  std::string feature;     // segment or observable name
  double force_n = 0;      // curve points only
  double value = 0;
  double band = 0;
  // Degrees of freedom of the band's estimate (0: known, or from the prediction's own few
  // replicates; the band test is then a chi-square, else an F test).
  double band_dof = 0;
  double weight = 1;       // in the objective: sum weight * value^2
  // Curve points: the band's lag-1 correlation along the branch (TestCurves::
  // scatter_lag1_correlation of prediction and measurement, weighted by their variances).
  double band_lag1_correlation = 0;
};

std::vector<ResidualEntry> compute_residuals(const TestSet& predicted, const TestSet& measured,
                                             const SegmentSettings& settings);

// Statistics of one group of residuals (a segment or an observable, of one test or pooled).
struct FeatureStats {
  std::string test;  // "all" when pooled over tests
  std::string feature;
  bool is_curve = true;
  std::size_t n = 0;
  double mean = 0;       // signed normalised residual
  double rms = 0;
  double band_rms = 0;
  double z_mean = 0;     // mean of value / band
  double z_rms = 0;      // rms of value / band: ~1 for packing noise alone
  double band_p = 1;     // chi-square test of sum (value/band)^2 against n dof (F test, see band_dof)
  double band_dof = 0;   // degrees of freedom of the band estimate (0: exact; chi-square)
  double durbin_watson = 0;  // curve segments of one test only (NaN otherwise)
  std::size_t runs = 0;
  double runs_p = 1;
  bool beyond_band = false;  // band_p below its Bonferroni level
  bool structured = false;   // runs_p below its Bonferroni level
  bool flagged() const { return beyond_band || structured; }
};

struct WhereAnalysis {
  std::vector<FeatureStats> per_test;  // each test x (segment | observable)
  std::vector<FeatureStats> pooled;    // each segment | observable over all tests
  std::vector<FeatureStats> by_test;   // each test, all its curve residuals
  double curve_rms = 0;                // total gap on the curves
  double observable_rms = 0;
  double objective = 0;                // sum weight * value^2
  double noise_floor = 0;              // expected objective under the band alone
  double band_level = 1;               // Bonferroni-split alpha of the band tests
  double runs_level = 1;               // Bonferroni-split alpha of the runs tests
  bool structured_gap = false;         // any per-test feature flagged
  const FeatureStats* pooled_feature(const std::string& feature) const;
};

WhereAnalysis locate_gap(const std::vector<ResidualEntry>& residuals, const SegmentSettings& settings);

// Sum of weight * value^2 over the entries for which keep(entry) is true.
template <class Keep>
double weighted_sum_of_squares(const std::vector<ResidualEntry>& residuals, Keep keep) {
  double s = 0;
  for (const auto& r : residuals)
    if (keep(r)) s += r.weight * r.value * r.value;
  return s;
}

}  // namespace graincal::diagnosis
