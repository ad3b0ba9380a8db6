#include "analysis/objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "analysis/force_grid.hpp"
#include "core/observable_registry.hpp"
#include "core/wall_pressure.hpp"
#include "numerics/statistics.hpp"

namespace graincal {

Curve simulated_curve(const SimulationResult& result, double compliance_m_per_n) {
  Curve curve;
  const auto& s = result.series;
  double z0 = 0;
  bool started = false;
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s.stage[k] < static_cast<int>(Stage::preload)) continue;
    if (!started) {
      z0 = s.piston_z_m[k];
      started = true;
    }
    curve.time_s.push_back(s.time_s[k]);
    curve.displacement_m.push_back(z0 - s.piston_z_m[k] + compliance_m_per_n * s.piston_force_n[k]);
    curve.force_n.push_back(s.piston_force_n[k]);
  }
  return curve;
}

std::vector<double> displacement_at_forces(const Curve& branch, const std::vector<double>& forces) {
  std::vector<double> out(forces.size(), std::nan(""));
  if (branch.size() == 0 || forces.empty()) return out;
  const double spacing = forces.size() > 1 ? std::abs(forces[1] - forces[0]) : 0;
  const bool increasing = forces.size() < 2 || forces.back() > forces.front();
  for (std::size_t g = 0; g < forces.size(); ++g) {
    const double f = forces[g];
    double sum = 0;
    int count = 0;
    for (std::size_t k = 0; k < branch.size(); ++k)
      if (std::abs(branch.force_n[k] - f) <= 0.5 * spacing) {
        sum += branch.displacement_m[k];
        ++count;
      }
    if (count >= 3) {
      out[g] = sum / count;
      continue;
    }
    // Sparse data: interpolate where the branch first crosses f in its own direction.
    for (std::size_t k = 1; k < branch.size(); ++k) {
      const double a = branch.force_n[k - 1], b = branch.force_n[k];
      const bool crosses = increasing ? (a < f && b >= f) : (a > f && b <= f);
      if (crosses) {
        const double w = (f - a) / (b - a);
        out[g] = branch.displacement_m[k - 1] + w * (branch.displacement_m[k] - branch.displacement_m[k - 1]);
        break;
      }
    }
    if (std::isnan(out[g]) && count > 0) out[g] = sum / count;
  }
  return out;
}

namespace {

// The [[test]] key a measured wall or base reading comes under (core/observable_registry.hpp).
std::string test_key_of(const char* observable_name) { return find_observable(observable_name)->test_key; }

void summarise(BranchComparison& b) {
  const std::size_t n = b.force_n.size();
  b.mean_m.assign(n, 0);
  b.scatter_m.assign(n, 0);
  const double reps = static_cast<double>(b.replicate_m.size());
  for (std::size_t g = 0; g < n; ++g) {
    double sum = 0, sum2 = 0;
    for (const auto& r : b.replicate_m) {
      sum += r[g];
      sum2 += r[g] * r[g];
    }
    b.mean_m[g] = sum / reps;
    b.scatter_m[g] = reps > 1 ? std::sqrt(std::max(0.0, (sum2 - sum * sum / reps) / (reps - 1))) : 0;
  }
}

// Fills gaps (NaN: a replicate that never reached a grid force) with the branch's last value.
void fill_gaps(std::vector<double>& v) {
  double last = std::nan("");
  for (double& x : v) {
    if (std::isnan(x)) x = last;
    else last = x;
  }
  double first = std::nan("");
  for (auto it = v.rbegin(); it != v.rend(); ++it) {
    if (std::isnan(*it)) *it = first;
    else first = *it;
  }
}

}  // namespace

ObjectiveValue evaluate_objective(const std::vector<TestCase>& tests,
                                  const std::vector<std::vector<SimulationResult>>& replicates,
                                  const ObjectiveSettings& settings) {
  if (replicates.size() != tests.size()) throw std::invalid_argument("one replicate set per test is needed");
  ObjectiveValue out;
  std::size_t seeds = replicates.empty() ? 0 : replicates.front().size();
  for (const auto& r : replicates) seeds = std::min(seeds, r.size());
  out.replicate_residuals.assign(seeds, {});
  double total_weight = 0, scatter_sum = 0;
  for (std::size_t t = 0; t < tests.size(); ++t) {
    const auto& test = tests[t];
    const Protocol& protocol = test.scenario.protocol;
    const Branches measured = split_branches(test.measured, protocol.preload_force_n);
    const ForceGrid grid = make_force_grid(measured, protocol, settings);
    TestComparison cmp;
    cmp.test = test.name;
    cmp.scale_m = std::max(measured.peak_displacement_m, 1e-9);
    cmp.replicates = replicates[t].size();
    cmp.loading.force_n = grid.loading_force_n;
    cmp.unloading.force_n = grid.unloading_force_n;
    // Curves are aligned at the first loading grid force, averaged over many samples: the
    // single preload crossing moves with seating details and with position noise.
    const auto align = [&](std::vector<double>& load, std::vector<double>& unload) {
      fill_gaps(load);
      fill_gaps(unload);
      const double ref = load.front();
      for (double& v : load) v -= ref;
      for (double& v : unload) v -= ref;
    };
    cmp.loading.measured_m = displacement_at_forces(measured.loading, grid.loading_force_n);
    cmp.unloading.measured_m = displacement_at_forces(measured.unloading, grid.unloading_force_n);
    align(cmp.loading.measured_m, cmp.unloading.measured_m);
    for (const auto& result : replicates[t]) {
      const Branches sim = split_branches(simulated_curve(result, test.scenario.compliance_m_per_n), protocol.preload_force_n);
      auto load = displacement_at_forces(sim.loading, grid.loading_force_n);
      auto unload = displacement_at_forces(sim.unloading, grid.unloading_force_n);
      align(load, unload);
      cmp.loading.replicate_m.push_back(load);
      cmp.unloading.replicate_m.push_back(unload);
    }
    if (replicates[t].empty()) throw std::invalid_argument("test '" + test.name + "' has no successful replicate");
    summarise(cmp.loading);
    summarise(cmp.unloading);
    const auto add_branch = [&](const BranchComparison& b, double weight) {
      if (weight <= 0) return;
      const double w = std::sqrt(weight / static_cast<double>(b.force_n.size()));
      for (std::size_t g = 0; g < b.force_n.size(); ++g) {
        out.residuals.push_back(w * (b.mean_m[g] - b.measured_m[g]) / cmp.scale_m);
        for (std::size_t s = 0; s < seeds; ++s)
          out.replicate_residuals[s].push_back(w * (b.replicate_m[s][g] - b.measured_m[g]) / cmp.scale_m);
        scatter_sum += std::pow(w * b.scatter_m[g] / cmp.scale_m, 2);
      }
      total_weight += weight;
    };
    add_branch(cmp.loading, settings.loading_weight);
    add_branch(cmp.unloading, settings.unloading_weight);
    // One relative residual per measured scalar, like a branch of weight w.
    const auto add_scalar = [&](const std::string& name, double measured_value, double weight, auto simulated_of) {
      if (!(measured_value > 0) || weight <= 0) return;
      const double w = std::sqrt(weight);
      std::vector<double> reps;
      for (const auto& result : replicates[t]) {
        const double v = simulated_of(result);
        reps.push_back(std::isfinite(v) ? v : 0.0);  // no loading rows: as far off as it can be
      }
      const auto [mean, deviation] = mean_and_deviation(reps);
      const double scatter = reps.size() > 1 ? deviation : 0.0;
      cmp.scalars.push_back({name, measured_value, mean, scatter});
      out.scalar_residuals.push_back(out.residuals.size());
      out.residuals.push_back(w * (mean - measured_value) / measured_value);
      for (std::size_t s = 0; s < seeds; ++s)
        out.replicate_residuals[s].push_back(w * (reps[s] - measured_value) / measured_value);
      scatter_sum += std::pow(w * scatter / measured_value, 2);
      total_weight += weight;
    };
    add_scalar(test_key_of(observable::lateral_stress_ratio), test.measured_lateral_pressure_ratio, settings.lateral_pressure_ratio_weight,
               [&](const SimulationResult& r) { return lateral_pressure_ratio_loading(r.series, test.scenario.apparatus); });
    add_scalar(test_key_of(observable::base_piston_ratio), test.measured_base_to_piston_ratio, settings.base_to_piston_ratio_weight,
               [&](const SimulationResult& r) { return base_to_piston_ratio_loading(r.series); });
    out.tests.push_back(std::move(cmp));
  }
  for (double r : out.residuals) out.value += r * r;
  out.nrmse = total_weight > 0 ? std::sqrt(out.value / total_weight) : 0;
  out.seed_scatter_nrmse = total_weight > 0 ? std::sqrt(scatter_sum / total_weight) : 0;
  return out;
}

}  // namespace graincal
