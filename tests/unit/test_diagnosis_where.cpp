// The "where" step and the exact machine-compliance transform, on hand-built curves.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "diagnosis/diagnosis.hpp"
#include "diagnosis/effects/registry.hpp"
#include "core/error.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {
// A test with a linear loading branch d = 1e-5 m/N (F - 100) up to 1100 N (peak 10 mm)
// and a linear unloading to 5 mm at 100 N; 50 and 40 points, band 0.05 mm.
TestCurves linear_test() {
  TestCurves t;
  t.name = "linear";
  t.bed_height_m = 0.06;
  t.piston_area_m2 = 7.854e-3;
  t.zero_force_n = 100;
  for (double f : force_grid(100, 1100, 50)) {
    t.loading.force_n.push_back(f);
    t.loading.displacement_m.push_back(1e-5 * (f - 100));
  }
  for (double f : force_grid(1100, 100, 40)) {
    t.unloading.force_n.push_back(f);
    t.unloading.displacement_m.push_back(5e-3 + 5e-6 * (f - 100));
  }
  t.loading.scatter_m.assign(50, 5e-5);
  t.unloading.scatter_m.assign(40, 5e-5);
  derive_curve_observables(t);
  return t;
}
}  // namespace

TEST(DiagnosisWhere, SegmentsFollowTheForceFractions) {
  const TestCurves t = linear_test();
  const auto r = compute_residuals({t}, {t}, SegmentSettings{});
  std::map<std::string, int> n;
  for (const auto& e : r)
    if (e.is_curve) n[e.feature]++;
  // Loading grid 120, 140, ..., 1100 N: seating up to 200 N (10 % of 1000 N): 5 points;
  // early up to 650 N: 22 more; late: 23. Unloading grid 1075 ... 100 N in 25 N steps: the
  // top 30 % of the 1000 N drop (>= 800 N): 12 points; tail 28.
  EXPECT_EQ(n[segment::seating], 5);
  EXPECT_EQ(n[segment::early_loading], 22);
  EXPECT_EQ(n[segment::late_loading], 23);
  EXPECT_EQ(n[segment::first_unloading], 12);
  EXPECT_EQ(n[segment::unloading_tail], 28);
}

TEST(DiagnosisWhere, CurveObservablesByHand) {
  const TestCurves t = linear_test();
  EXPECT_NEAR(t.observables.at(observable::peak_strain), 0.01 / 0.06, 1e-12);
  EXPECT_NEAR(t.observables.at(observable::residual_strain), 5e-3 / 0.06, 1e-12);
  // Unloading slope 5e-6 m/N: modulus = (1 / A) / (5e-6 / H0).
  EXPECT_NEAR(t.observables.at(observable::unloading_modulus), 0.06 / (7.854e-3 * 5e-6), 1e-3);
  // Between d_unl = 5e-3 + 5e-6 (F-100) and d_load = 1e-5 (F-100) from 1100 to 120 N
  // (the loading grid starts at 120 N): int (5e-3 - 5e-6 (F - 100)) dF = 5e-3*980 - 2.5e-6*(1000^2 - 20^2).
  EXPECT_NEAR(t.observables.at(observable::hysteresis_area), 5e-3 * 980 - 2.5e-6 * (1e6 - 400), 1e-9);
}

TEST(DiagnosisWhere, NoiseOnlyIsNotFlaggedAndAStepInTheUnloadingTailIs) {
  const TestCurves meas = linear_test();
  TestCurves pred = meas;
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 5e-5);
  for (auto* b : {&pred.loading, &pred.unloading})
    for (auto& d : b->displacement_m) d += noise(rng);
  const WhereAnalysis quiet = locate_gap(compute_residuals({pred}, {meas}, SegmentSettings{}), SegmentSettings{});
  EXPECT_FALSE(quiet.structured_gap);
  for (const auto& f : quiet.per_test) EXPECT_FALSE(f.flagged()) << f.feature;

  // Tail 0.2 mm too high in the model (4 bands): flagged there, by band and by runs.
  for (std::size_t i = 0; i < pred.unloading.size(); ++i)
    if (pred.unloading.force_n[i] < 800) pred.unloading.displacement_m[i] += 2e-4;
  const WhereAnalysis loud = locate_gap(compute_residuals({pred}, {meas}, SegmentSettings{}), SegmentSettings{});
  EXPECT_TRUE(loud.structured_gap);
  const FeatureStats* tail = loud.pooled_feature(segment::unloading_tail);
  ASSERT_NE(tail, nullptr);
  EXPECT_TRUE(tail->beyond_band);
  EXPECT_NEAR(tail->mean, 2e-4 / 0.01, 0.005);  // +2 % of the peak, within noise / sqrt(n)
  EXPECT_FALSE(loud.pooled_feature(segment::late_loading)->beyond_band);
}

TEST(DiagnosisWhere, MachineComplianceIsTheExactSeriesSpring) {
  TestCurves t = linear_test();
  const double c = 4e-7;
  const Effect& compliance = find_effect("machine_compliance");
  ASSERT_TRUE(compliance.exact());
  const TestCurves before = t;
  compliance.transform(t, {{"compliance", c}});
  for (std::size_t i = 0; i < t.loading.size(); ++i)
    EXPECT_DOUBLE_EQ(t.loading.displacement_m[i], before.loading.displacement_m[i] + c * (t.loading.force_n[i] - 100));
  // In series: 1/k' = 1/k + C for the unloading stiffness k = 1 / 5e-6 N/m.
  const double k = 1 / 5e-6, k_series = 1 / (1 / k + c);
  EXPECT_NEAR(t.observables.at(observable::unloading_modulus), k_series * 0.06 / 7.854e-3, 1e-3);
  // Hysteresis is unchanged: both branches shift by the same C (F - F0).
  EXPECT_NEAR(t.observables.at(observable::hysteresis_area), before.observables.at(observable::hysteresis_area), 1e-12);
}

TEST(DiagnosisWhere, ResidualsRefuseMismatchedGrids) {
  TestCurves a = linear_test(), b = linear_test();
  b.loading.force_n[3] += 1;
  EXPECT_THROW(compute_residuals({a}, {b}, SegmentSettings{}), graincal::ConfigError);
}

TEST(DiagnosisParameters, UnitBoxRoundTripsOnBothScales) {
  const ParamSpec log_spec{.name = "G", .unit = "Pa", .lower = 1e6, .upper = 1e8, .log_scale = true, .description = "modulus"};
  EXPECT_NEAR(to_unit(log_spec, 1e7), 0.5, 1e-12);
  EXPECT_NEAR(from_unit(log_spec, 0.5), 1e7, 1e-3);
  const ParamSpec lin{.name = "mu", .unit = "1", .lower = 0.1, .upper = 0.9, .description = "friction"};
  EXPECT_NEAR(from_unit(lin, to_unit(lin, 0.34)), 0.34, 1e-12);
  EXPECT_DOUBLE_EQ(to_unit(lin, 2.0), 1.0);  // clamped
  // sigma on the unit box 0.01 -> 0.008 linear; log: value ln(100) 0.01.
  EXPECT_NEAR(unit_sigma_to_physical(lin, 0.5, 0.01), 0.008, 1e-12);
  EXPECT_NEAR(unit_sigma_to_physical(log_spec, 1e7, 0.01), 1e7 * std::log(100.0) * 0.01, 1e-6);
}

TEST(DiagnosisWhere, ANoisyObservableWeighsLessThanACurvePoint) {
  // Curve bands: 0.05 mm of the 10 mm peak in both curves, hypot 0.71 %. The peak strain's
  // scatter is 0.5 % of its value (more precise than a point: weight 1), the residual strain's
  // 5 % (weight (0.71 / 5)^2 = 0.02).
  TestCurves meas = linear_test();
  TestCurves pred = meas;
  pred.observable_scatter[observable::peak_strain] = 0.005 * pred.observables.at(observable::peak_strain);
  pred.observable_scatter[observable::residual_strain] = 0.05 * pred.observables.at(observable::residual_strain);
  SegmentSettings s;
  const auto weight_of = [](const std::vector<ResidualEntry>& r, const char* feature) {
    for (const auto& e : r)
      if (e.feature == feature) return e.weight;
    return -1.0;
  };
  const auto plain = compute_residuals({pred}, {meas}, s);
  EXPECT_DOUBLE_EQ(weight_of(plain, observable::residual_strain), 1.0);
  s.weigh_observables_by_noise = true;
  const auto weighed = compute_residuals({pred}, {meas}, s);
  EXPECT_NEAR(weight_of(weighed, observable::peak_strain), 1.0, 1e-9);
  EXPECT_NEAR(weight_of(weighed, observable::residual_strain), 0.02, 1e-9);
}

TEST(DiagnosisWhere, APreciseObservableWeighsByItsBandUpToItsWholeCurve) {
  // Curve band hypot(0.05, 0.05) mm of 10 mm = 0.71 %. Allowed above 1, the peak strain's
  // weight is (0.71 / 0.5)^2 = 2; the residual strain's stays (0.71 / 5)^2 = 0.02; the bulk
  // density's band is the 0.1 % floor, (0.71 / 0.1)^2 = 50, capped at the 90 curve points
  // only when its band is below 0.075 %: at 0.01 % (floor lowered) it weighs 90.
  TestCurves meas = linear_test();
  meas.observables[observable::bulk_density] = 700;
  TestCurves pred = meas;
  pred.observable_scatter[observable::peak_strain] = 0.005 * pred.observables.at(observable::peak_strain);
  pred.observable_scatter[observable::residual_strain] = 0.05 * pred.observables.at(observable::residual_strain);
  SegmentSettings s;
  s.weigh_observables_by_noise = true;
  s.max_observable_noise_weight = std::numeric_limits<double>::infinity();
  const auto weight_of = [&](const char* feature) {
    for (const auto& e : compute_residuals({pred}, {meas}, s))
      if (e.feature == feature) return e.weight;
    return -1.0;
  };
  EXPECT_NEAR(weight_of(observable::peak_strain), 2.0, 1e-9);
  EXPECT_NEAR(weight_of(observable::residual_strain), 0.02, 1e-9);
  EXPECT_NEAR(weight_of(observable::bulk_density), 50.0, 1e-9);
  s.min_band_fraction = 1e-4;
  EXPECT_NEAR(weight_of(observable::bulk_density), 90.0, 1e-9);
  s.max_observable_noise_weight = 10;
  EXPECT_NEAR(weight_of(observable::bulk_density), 10.0, 1e-9);
}

TEST(DiagnosisWhere, TheRunsTestKnowsTheNoiseIsCorrelatedAlongABranch) {
  // 400 replicates of a 20-point branch whose deviations are AR(1), rho = 0.7, with a standard
  // deviation growing 10-fold along it (normalised away point by point): the estimate's
  // sampling error is ~ 1 / sqrt(2 * 400 * 19) = 0.008 (two branch sets), 0.04 is 5 of it.
  std::mt19937 rng(11);
  std::normal_distribution<double> w;
  std::vector<BranchCurve> store(800);
  std::vector<std::vector<const BranchCurve*>> sets(2);
  for (std::size_t k = 0; k < store.size(); ++k) {
    double e = w(rng);
    for (int i = 0; i < 20; ++i) {
      if (i) e = 0.7 * e + std::sqrt(1 - 0.49) * w(rng);
      store[k].displacement_m.push_back(1e-3 * i + 1e-5 * (1 + 0.5 * i) * e);
    }
    sets[k % 2].push_back(&store[k]);
  }
  EXPECT_NEAR(replicate_lag1_correlation(sets), 0.7, 0.04);
  EXPECT_DOUBLE_EQ(replicate_lag1_correlation({{&store[0], &store[1]}}), 0.0);  // < 3 replicates

  // The band's correlation is its two halves' weighted by their variances (prediction and lab
  // bands are equally wide here). An unloading branch 2 % of the peak above the lab in its
  // first half and below in its second, inside the band, is "structured" by the independent
  // runs test and not against noise correlated at 0.8.
  TestCurves meas = linear_test();
  TestCurves pred = meas;
  for (std::size_t i = 0; i < pred.unloading.size(); ++i)
    pred.unloading.displacement_m[i] += (i < pred.unloading.size() / 2 ? 1 : -1) * 2e-4;
  const auto residuals = [&](double pred_rho, double meas_rho) {
    pred.scatter_lag1_correlation = pred_rho;
    meas.scatter_lag1_correlation = meas_rho;
    return compute_residuals({pred}, {meas}, SegmentSettings{});
  };
  for (const auto& e : residuals(0.8, 0.0)) {
    if (e.is_curve) {
      EXPECT_NEAR(e.band_lag1_correlation, 0.4, 1e-12);
    }
  }
  const auto tail_structured = [&](double rho) {
    return locate_gap(residuals(rho, rho), SegmentSettings{}).pooled_feature(segment::unloading_tail)->structured;
  };
  EXPECT_TRUE(tail_structured(0.0));
  EXPECT_FALSE(tail_structured(0.8));
}

TEST(DiagnosisWhere, ABandEstimatedOnFewDegreesOfFreedomIsTestedByF) {
  // The peak strain off by 6 bands: flagged against an exact band (chi-square, p ~ 2e-9);
  // with a band from 3 replicates (2 dof) a t of 6 has p = 0.027, above the Bonferroni level
  // (0.05 / 11 features), and is not; with 11 dof (12 replicates) p = 1.3e-4, and it is.
  TestCurves meas = linear_test();
  TestCurves pred = meas;
  const double peak_strain = meas.observables.at(observable::peak_strain);
  pred.observable_scatter[observable::peak_strain] = 0.01 * peak_strain;
  pred.observables[observable::peak_strain] = 1.06 * peak_strain;
  const auto flagged = [&](double dof) {
    pred.scatter_dof = dof;
    const WhereAnalysis w = locate_gap(compute_residuals({pred}, {meas}, SegmentSettings{}), SegmentSettings{});
    return w.pooled_feature(observable::peak_strain)->beyond_band;
  };
  EXPECT_TRUE(flagged(0));
  EXPECT_FALSE(flagged(2));
  EXPECT_TRUE(flagged(11));
  // The combined band's degrees of freedom (Welch-Satterthwaite) reach the residuals. An
  // observable's measurement has no band: the peak strain's is the prediction's 11 (the
  // other observables have no predicted scatter either: an exact floor, 0). A curve point
  // adds an exact measured band equal to the predicted one: (2 v)^2 / (v^2 / 11) = 44.
  pred.scatter_dof = 11;
  for (const auto& r : compute_residuals({pred}, {meas}, SegmentSettings{}))
    EXPECT_NEAR(r.band_dof, r.is_curve ? 44 : r.feature == observable::peak_strain ? 11 : 0, 1e-9) << r.feature;
}

TEST(DiagnosisWhere, TheExcessGapIsCountedFeatureByFeature) {
  // 39 curve points at half their band and one observable 6 bands off (band b = 0.01). Over
  // all residuals at once the curve's shortfall (39 * 0.75 b^2) would cancel most of the
  // observable's excess (35 b^2): sqrt(5.75) b. Feature by feature it is sqrt(35) b.
  std::vector<ResidualEntry> r;
  for (int i = 0; i < 39; ++i) {
    ResidualEntry e;
    e.feature = i < 20 ? "early_loading" : "late_loading";
    e.value = (i % 2 ? 0.5 : -0.5) * 0.01;
    e.band = 0.01;
    r.push_back(e);
  }
  ResidualEntry k;
  k.is_curve = false;
  k.feature = observable::base_piston_ratio;
  k.value = -0.06;
  k.band = 0.01;
  r.push_back(k);
  EXPECT_NEAR(excess_gap(r), std::sqrt(35.0) * 0.01, 1e-12);
  // The same observable in two tests is two features.
  r.push_back(k);
  r.back().test = 1;
  EXPECT_NEAR(excess_gap(r), std::sqrt(70.0) * 0.01, 1e-12);
}
