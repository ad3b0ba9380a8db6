#include "diagnosis/curves.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "numerics/statistics.hpp"
#include "core/error.hpp"

namespace graincal::diagnosis {

bool observable_is_unloading(const std::string& name) {
  return name == observable::unloading_modulus || name == observable::residual_strain ||
         name == observable::hysteresis_area;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  if (x.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (x.size() == 1) return y.front();
  const bool ascending = x.back() >= x.front();
  for (std::size_t i = 1; i < x.size(); ++i) {
    const bool inside = ascending ? x0 <= x[i] : x0 >= x[i];
    if (inside || i + 1 == x.size()) {
      const double span = x[i] - x[i - 1];
      const double t = span == 0 ? 0 : (x0 - x[i - 1]) / span;
      return y[i - 1] + t * (y[i] - y[i - 1]);
    }
  }
  return y.back();
}

double replicate_lag1_correlation(const std::vector<std::vector<const BranchCurve*>>& branch_sets) {
  // Every replicate's standardised deviations, one block each (pairs never span two blocks).
  std::vector<double> z;
  std::vector<std::size_t> block_starts;
  for (const auto& reps : branch_sets) {
    if (reps.size() < 3) continue;
    const std::size_t n = reps.front()->displacement_m.size();
    std::vector<double> mean(n, 0), sd(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<double> at_point;
      for (const auto* r : reps) at_point.push_back(r->displacement_m[i]);
      const auto stats = mean_and_deviation(at_point);
      mean[i] = stats.mean;
      sd[i] = stats.standard_deviation;
    }
    for (const auto* r : reps) {
      block_starts.push_back(z.size());
      for (std::size_t i = 0; i < n; ++i) z.push_back(sd[i] > 0 ? (r->displacement_m[i] - mean[i]) / sd[i] : 0.0);
    }
  }
  return lag1_autocorrelation(z, block_starts);
}

void derive_curve_observables(TestCurves& test) {
  const auto& load = test.loading;
  const auto& unload = test.unloading;
  if (load.size() < 2 || unload.size() < 2 || test.bed_height_m <= 0) return;
  const double h0 = test.bed_height_m;
  test.observables[observable::peak_strain] = load.displacement_m.back() / h0;
  test.observables[observable::residual_strain] = unload.displacement_m.back() / h0;

  // The unloading branch starts at the peak of the loading branch (the grid omits the peak).
  std::vector<double> uf{load.force_n.back()}, ud{load.displacement_m.back()};
  uf.insert(uf.end(), unload.force_n.begin(), unload.force_n.end());
  ud.insert(ud.end(), unload.displacement_m.begin(), unload.displacement_m.end());

  // Secant stiffness over the first kFirstUnloadingFraction of the unloading force drop,
  // as a constrained modulus: (dF / A) / (dd / H0).
  const double f_peak = uf.front();
  const double f_end = uf.back();
  const double f_lower = f_peak - kFirstUnloadingFraction * (f_peak - f_end);
  const double dd = ud.front() - interpolate(uf, ud, f_lower);
  if (test.piston_area_m2 > 0 && dd > 0)
    test.observables[observable::unloading_modulus] =
        ((f_peak - f_lower) / test.piston_area_m2) / (dd / h0);

  // Hysteresis: trapezoid integral of (d_unloading - d_loading) dF down the unloading branch
  // where the loading branch is defined.
  const double f_load_min = load.force_n.front();
  double area = 0;
  for (std::size_t i = 1; i < uf.size(); ++i) {
    const double fa = uf[i - 1];
    if (fa <= f_load_min) break;
    const double fb = std::max(uf[i], f_load_min);  // the last interval ends where loading starts
    const double db = interpolate(uf, ud, fb);
    const double ga = ud[i - 1] - interpolate(load.force_n, load.displacement_m, fa);
    const double gb = db - interpolate(load.force_n, load.displacement_m, fb);
    area += 0.5 * (ga + gb) * (fa - fb);
  }
  test.observables[observable::hysteresis_area] = area;
}

namespace {
// Displacement where the force first crosses `target`, scanning from `begin` in the given
// direction (rising for loading, falling for unloading), linearly interpolated.
double first_crossing(const Curve& c, double target, bool rising) {
  for (std::size_t i = 1; i < c.size(); ++i) {
    const double fa = c.force_n[i - 1], fb = c.force_n[i];
    const bool crossed = rising ? (fa < target && fb >= target) : (fa > target && fb <= target);
    if (crossed) {
      const double t = (target - fa) / (fb - fa);
      return c.displacement_m[i - 1] + t * (c.displacement_m[i] - c.displacement_m[i - 1]);
    }
  }
  throw ConfigError("curve never reaches the grid force " + std::to_string(target) + " N");
}
}  // namespace

TestCurves resample_branches(const std::string& name, const Branches& branches,
                             const std::vector<double>& loading_grid_n,
                             const std::vector<double>& unloading_grid_n, double bed_height_m,
                             double piston_area_m2, double preload_force_n) {
  TestCurves t;
  t.name = name;
  t.bed_height_m = bed_height_m;
  t.piston_area_m2 = piston_area_m2;
  t.zero_force_n = preload_force_n;
  for (double f : loading_grid_n) {
    t.loading.force_n.push_back(f);
    t.loading.displacement_m.push_back(first_crossing(branches.loading, f, true));
  }
  for (double f : unloading_grid_n) {
    t.unloading.force_n.push_back(f);
    t.unloading.displacement_m.push_back(first_crossing(branches.unloading, f, false));
  }
  derive_curve_observables(t);
  return t;
}

}  // namespace graincal::diagnosis
