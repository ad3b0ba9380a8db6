#include "diagnosis/residuals.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "numerics/statistics.hpp"
#include "diagnosis/effects/effect.hpp"
#include "core/error.hpp"

namespace graincal::diagnosis {
namespace {

double scatter_at(const std::vector<double>& s, std::size_t i) { return i < s.size() ? s[i] : 0.0; }

// Welch-Satterthwaite degrees of freedom of hypot(a, b) with a, b estimated on dof_a, dof_b
// (0: exact, infinite degrees of freedom). 0 when both are exact.
double combined_dof(double a, double dof_a, double b, double dof_b) {
  const double va = a * a, vb = b * b;
  const double denominator = (dof_a > 0 ? va * va / dof_a : 0.0) + (dof_b > 0 ? vb * vb / dof_b : 0.0);
  return denominator > 0 ? (va + vb) * (va + vb) / denominator : 0.0;
}

const char* loading_segment(double f, double f0, double fmax, const SegmentSettings& s) {
  const double u = (f - f0) / (fmax - f0);
  if (u <= s.seating_fraction) return segment::seating;
  if (u <= s.early_late_split) return segment::early_loading;
  return segment::late_loading;
}

void check_same_grid(const BranchCurve& p, const BranchCurve& m, const std::string& test) {
  if (p.size() != m.size())
    throw ConfigError("test '" + test + "': predicted and measured branches have different grids");
  for (std::size_t i = 0; i < p.size(); ++i)
    if (std::abs(p.force_n[i] - m.force_n[i]) > 1e-9 * std::max(1.0, std::abs(m.force_n[i])))
      throw ConfigError("test '" + test + "': predicted and measured force grids differ");
}

FeatureStats summarise(const std::string& test, const std::string& feature, bool is_curve,
                       const std::vector<const ResidualEntry*>& group) {
  FeatureStats st;
  st.test = test;
  st.feature = feature;
  st.is_curve = is_curve;
  st.n = group.size();
  std::vector<double> values;
  double sum = 0, sum2 = 0, band2 = 0, z = 0, z2 = 0, band_rho = 0;
  // The band test's denominator degrees of freedom: the least of the group's (0: exact).
  double band_dof = std::numeric_limits<double>::infinity();
  for (const auto* r : group) {
    if (r->band_dof > 0) band_dof = std::min(band_dof, r->band_dof);
    values.push_back(r->value);
    sum += r->value;
    sum2 += r->value * r->value;
    band2 += r->band * r->band;
    z += r->value / r->band;
    z2 += (r->value / r->band) * (r->value / r->band);
    band_rho += r->band_lag1_correlation;
  }
  const double n = static_cast<double>(st.n);
  if (st.n == 0) return st;
  st.mean = sum / n;
  st.rms = std::sqrt(sum2 / n);
  st.band_rms = std::sqrt(band2 / n);
  st.z_mean = z / n;
  st.z_rms = std::sqrt(z2 / n);
  // With a band estimated on few degrees of freedom, (value / band) is Student-t, not normal
  // distributed, and the chi-square test would flag noise (with 7 degrees of freedom, 6 times
  // its nominal rate): the mean square is tested against F(n, band dof) instead.
  st.band_p = f_upper_tail(z2 / n, n, band_dof);
  st.band_dof = std::isfinite(band_dof) ? band_dof : 0.0;
  st.durbin_watson = std::numeric_limits<double>::quiet_NaN();
  if (is_curve) {
    st.durbin_watson = durbin_watson(values);
    const RunsTest runs = runs_test(values, band_rho / n);
    st.runs = runs.runs;
    st.runs_p = runs.p_value;
  }
  return st;
}

}  // namespace

std::vector<ResidualEntry> compute_residuals(const TestSet& predicted, const TestSet& measured,
                                             const SegmentSettings& settings) {
  if (predicted.size() != measured.size())
    throw ConfigError("predicted and measured test sets differ in size");
  std::vector<ResidualEntry> out;
  for (std::size_t t = 0; t < measured.size(); ++t) {
    const TestCurves& m = measured[t];
    const auto it = std::find_if(predicted.begin(), predicted.end(),
                                 [&](const TestCurves& p) { return p.name == m.name; });
    if (it == predicted.end()) throw ConfigError("no prediction for test '" + m.name + "'");
    const TestCurves& p = *it;
    check_same_grid(p.loading, m.loading, m.name);
    check_same_grid(p.unloading, m.unloading, m.name);
    const double peak = m.loading.displacement_m.back();
    if (!(peak > 0)) throw ConfigError("test '" + m.name + "': measured peak displacement is not positive");
    const double f0 = m.zero_force_n, fmax = m.loading.force_n.back(), fend = m.unloading.force_n.back();
    auto add_branch = [&](const BranchCurve& pb, const BranchCurve& mb, bool unloading) {
      for (std::size_t i = 0; i < mb.size(); ++i) {
        ResidualEntry r;
        r.test = t;
        r.test_name = m.name;
        r.unloading = unloading;
        r.force_n = mb.force_n[i];
        r.feature = unloading ? (fmax - r.force_n <= settings.first_unloading_fraction * (fmax - fend)
                                     ? segment::first_unloading
                                     : segment::unloading_tail)
                              : loading_segment(r.force_n, f0, fmax, settings);
        r.value = (pb.displacement_m[i] - mb.displacement_m[i]) / peak;
        r.band_dof = combined_dof(scatter_at(pb.scatter_m, i), p.scatter_dof, scatter_at(mb.scatter_m, i), m.scatter_dof);
        r.band = std::max(std::hypot(scatter_at(pb.scatter_m, i), scatter_at(mb.scatter_m, i)) / peak,
                          settings.min_band_fraction);
        const double vp = scatter_at(pb.scatter_m, i) * scatter_at(pb.scatter_m, i);
        const double vm = scatter_at(mb.scatter_m, i) * scatter_at(mb.scatter_m, i);
        if (vp + vm > 0)
          r.band_lag1_correlation = (vp * p.scatter_lag1_correlation + vm * m.scatter_lag1_correlation) / (vp + vm);
        out.push_back(std::move(r));
      }
    };
    const std::size_t curve_begin = out.size();
    add_branch(p.loading, m.loading, false);
    add_branch(p.unloading, m.unloading, true);
    // The median band of this test's curve points: the noise an observable is weighed against.
    std::vector<double> curve_bands;
    for (std::size_t i = curve_begin; i < out.size(); ++i) curve_bands.push_back(out[i].band);
    std::nth_element(curve_bands.begin(), curve_bands.begin() + static_cast<std::ptrdiff_t>(curve_bands.size() / 2),
                     curve_bands.end());
    const double curve_band = curve_bands.empty() ? 0.0 : curve_bands[curve_bands.size() / 2];
    for (const auto& [name, meas] : m.observables) {
      const auto pv = p.observables.find(name);
      if (pv == p.observables.end() || meas == 0) continue;
      auto scatter = [&](const TestCurves& c) {
        const auto s = c.observable_scatter.find(name);
        return s == c.observable_scatter.end() ? 0.0 : s->second;
      };
      ResidualEntry r;
      r.test = t;
      r.test_name = m.name;
      r.is_curve = false;
      r.unloading = observable_is_unloading(name);
      r.feature = name;
      r.value = (pv->second - meas) / std::abs(meas);
      r.band = std::max(std::hypot(scatter(p), scatter(m)) / std::abs(meas), settings.min_band_fraction);
      r.band_dof = combined_dof(scatter(p), p.scatter_dof, scatter(m), m.scatter_dof);
      r.weight = settings.observable_weight;
      // A noisier observable counts for less, by its variance against a curve point's (a
      // Gaussian likelihood's 1 / band^2).
      // A precise one counts for more, up to max_observable_noise_weight and never more than
      // the whole curve of its test (its points are correlated along a branch; one scalar
      // outweighing all of them would leave the curve unfitted).
      if (settings.weigh_observables_by_noise && curve_band > 0)
        r.weight *= std::min({settings.max_observable_noise_weight, (curve_band / r.band) * (curve_band / r.band),
                              static_cast<double>(curve_bands.size())});
      out.push_back(std::move(r));
    }
  }
  return out;
}

const FeatureStats* WhereAnalysis::pooled_feature(const std::string& feature) const {
  for (const auto& f : pooled)
    if (f.feature == feature) return &f;
  return nullptr;
}

WhereAnalysis locate_gap(const std::vector<ResidualEntry>& residuals, const SegmentSettings& settings) {
  WhereAnalysis w;
  // Groups in first-seen order: (test, feature) and (feature).
  std::vector<std::pair<std::string, std::string>> keys;
  std::map<std::pair<std::string, std::string>, std::vector<const ResidualEntry*>> groups;
  std::vector<std::string> features, tests;
  std::map<std::string, std::vector<const ResidualEntry*>> pooled, per_test_curve;
  std::map<std::string, bool> feature_is_curve;
  double curve2 = 0, obs2 = 0;
  std::size_t n_curve = 0, n_obs = 0;
  for (const auto& r : residuals) {
    const auto key = std::make_pair(r.test_name, r.feature);
    if (!groups.count(key)) keys.push_back(key);
    groups[key].push_back(&r);
    if (!pooled.count(r.feature)) features.push_back(r.feature);
    pooled[r.feature].push_back(&r);
    feature_is_curve[r.feature] = r.is_curve;
    if (r.is_curve) {
      if (!per_test_curve.count(r.test_name)) tests.push_back(r.test_name);
      per_test_curve[r.test_name].push_back(&r);
      curve2 += r.value * r.value;
      ++n_curve;
    } else {
      obs2 += r.value * r.value;
      ++n_obs;
    }
    w.objective += r.weight * r.value * r.value;
    w.noise_floor += r.weight * r.band * r.band;
  }
  w.curve_rms = n_curve ? std::sqrt(curve2 / static_cast<double>(n_curve)) : 0;
  w.observable_rms = n_obs ? std::sqrt(obs2 / static_cast<double>(n_obs)) : 0;

  std::size_t curve_groups = 0;
  for (const auto& key : keys) curve_groups += feature_is_curve[key.second] ? 1 : 0;
  // Bonferroni: the family error rate alpha is split over the tests of each kind, so that
  // under packing noise alone the chance of any false flag stays below alpha per kind.
  w.band_level = settings.family_alpha / static_cast<double>(std::max<std::size_t>(1, keys.size()));
  w.runs_level = settings.family_alpha / static_cast<double>(std::max<std::size_t>(1, curve_groups));
  for (const auto& key : keys) {
    FeatureStats st = summarise(key.first, key.second, feature_is_curve[key.second], groups[key]);
    st.beyond_band = st.band_p < w.band_level;
    st.structured = st.is_curve && st.runs_p < w.runs_level;
    w.structured_gap = w.structured_gap || st.flagged();
    w.per_test.push_back(st);
  }
  for (const auto& f : features) {
    FeatureStats st = summarise("all", f, feature_is_curve[f], pooled[f]);
    // Sequences of different tests do not join: the runs test and Durbin-Watson of the
    // pooled feature are those of its most structured test, and the flags any test's.
    st.runs_p = 1;
    st.durbin_watson = std::numeric_limits<double>::quiet_NaN();
    for (const auto& t : w.per_test)
      if (t.feature == f) {
        st.beyond_band = st.beyond_band || t.beyond_band;
        st.structured = st.structured || t.structured;
        if (t.is_curve && t.runs_p <= st.runs_p) {
          st.runs_p = t.runs_p;
          st.runs = t.runs;
        }
        if (t.is_curve && !(t.durbin_watson >= st.durbin_watson)) st.durbin_watson = t.durbin_watson;
      }
    w.pooled.push_back(st);
  }
  for (const auto& t : tests) w.by_test.push_back(summarise(t, "all curve points", true, per_test_curve[t]));
  return w;
}

}  // namespace graincal::diagnosis
