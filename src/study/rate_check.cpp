#include "study/rate_check.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "analysis/force_grid.hpp"
#include "analysis/objective.hpp"
#include "core/error.hpp"
#include "core/parameter_space.hpp"
#include "study/calibration.hpp"

namespace graincal {

namespace {

// One run's curve on the check's force grids (loading then unloading), or empty on failure.
struct GridCurve {
  std::vector<double> displacement_m;
  double peak_travel_m = 0;
  double steps = 0, wall_time_s = 0;
  std::string failure;
};

GridCurve grid_curve(const Expected<SimulationResult>& result, const Protocol& protocol, std::size_t points) {
  GridCurve out;
  if (!result) {
    out.failure = result.error().message;
    return out;
  }
  const Branches b = split_branches(simulated_curve(*result), protocol.preload_force_n);
  const auto loading = displacement_at_forces(b.loading, diagnosis_loading_grid(protocol, points));
  const auto unloading = displacement_at_forces(b.unloading, diagnosis_unloading_grid(protocol, points));
  out.displacement_m = loading;
  out.displacement_m.insert(out.displacement_m.end(), unloading.begin(), unloading.end());
  out.peak_travel_m = b.peak_displacement_m;
  out.steps = result->steps;
  out.wall_time_s = result->wall_time_s;
  for (double d : out.displacement_m)
    if (!std::isfinite(d)) out.failure = "its curve does not span the protocol's force grid";
  return out;
}

// The paired shift of `fast` against `base` (same packings): at each grid point the mean
// over packings of the difference, so that what a speed change does to every packing (its
// bias) stays and the chaos it sets off in each (a change of speed perturbs the trajectory as
// any perturbation does) averages out; then its RMS over the grid.
RateCheckRow compare(const std::vector<GridCurve>& base, const std::vector<GridCurve>& fast, double preload_speedup,
                     double piston_speedup) {
  RateCheckRow row;
  row.preload_speedup = preload_speedup;
  row.piston_speedup = piston_speedup;
  std::vector<double> mean_shift;
  double pairs = 0;
  for (std::size_t k = 0; k < fast.size(); ++k) {
    if (!fast[k].failure.empty()) row.failures.push_back(fast[k].failure);
    row.mean_steps += fast[k].steps / static_cast<double>(fast.size());
    row.mean_wall_time_s += fast[k].wall_time_s / static_cast<double>(fast.size());
    if (!fast[k].failure.empty() || !base[k].failure.empty()) continue;
    mean_shift.resize(fast[k].displacement_m.size(), 0.0);
    for (std::size_t g = 0; g < mean_shift.size(); ++g)
      mean_shift[g] += fast[k].displacement_m[g] - base[k].displacement_m[g];
    row.peak_travel_shift_m += fast[k].peak_travel_m - base[k].peak_travel_m;
    pairs += 1;
  }
  if (pairs == 0) {
    row.shift_rms_m = NAN;
    return row;
  }
  double sum_sq = 0;
  for (double d : mean_shift) sum_sq += std::pow(d / pairs, 2);
  row.shift_rms_m = std::sqrt(sum_sq / static_cast<double>(mean_shift.size()));
  row.peak_travel_shift_m /= pairs;
  return row;
}

}  // namespace

double approach_speedup_for(double approach_speedup, double job_preload_speedup, double preload_speedup) {
  if (approach_speedup <= 0) return 0;
  return std::max(1.0, approach_speedup * job_preload_speedup / preload_speedup);
}

RateCheckResult check_rates(const CalibrationJob& job, Evaluator& evaluator, const RateCheckSettings& settings,
                            const std::function<void(const std::string&)>& say) {
  if (settings.test >= job.tests.size())
    throw ConfigError(fmt::format("rate check: there is no test {} (the job has {})", settings.test + 1, job.tests.size()));
  if (settings.seeds < 2 || job.packing_seeds.empty())
    throw ConfigError("rate check: the packing band needs at least two packing seeds");
  for (const auto* factors : {&settings.preload_factors, &settings.loading_factors})
    for (double f : *factors)
      if (!(f >= 1)) throw ConfigError(fmt::format("rate check: a speed-up factor must be at least 1, not {}", f));
  const TestCase& test = job.tests[settings.test];
  const Protocol& protocol = test.scenario.protocol;
  const ParameterSpace space(job.free);
  std::vector<double> start;
  for (const auto& p : job.free) start.push_back(p.start);

  RateCheckResult result;
  result.test_name = test.name;
  // The job's seeds first (their fills are cached from its fits), then the next unused ones.
  const std::size_t seeds = settings.seeds;
  for (std::size_t k = 0; k < std::min(seeds, job.packing_seeds.size()); ++k) result.seeds.push_back(job.packing_seeds[k]);
  std::uint32_t next = *std::max_element(job.packing_seeds.begin(), job.packing_seeds.end());
  while (result.seeds.size() < seeds) result.seeds.push_back(++next);
  const double base_preload = test.scenario.numerics.preload_speedup;
  const double base_loading = test.scenario.numerics.piston_speedup;
  const double base_approach = test.scenario.numerics.approach_speedup;

  // Runs the test's packings at the given speed-ups (one batch: the evaluator runs it in parallel).
  const auto run = [&](double preload_speedup, double piston_speedup) {
    std::vector<Scenario> scenarios;
    for (std::uint32_t seed : result.seeds)
      scenarios.push_back(replicate_scenario(
          test.scenario, space, start,
          [&](Scenario& s) {
            s.numerics.preload_speedup = preload_speedup;
            s.numerics.piston_speedup = piston_speedup;
            s.numerics.approach_speedup = approach_speedup_for(base_approach, base_preload, preload_speedup);
          },
          seed, 0));
    std::vector<GridCurve> curves;
    for (const auto& outcome : evaluator.run_all(scenarios))
      curves.push_back(grid_curve(outcome.result, protocol, settings.grid_points));
    return curves;
  };
  const auto announce = [&](const std::string& line) {
    if (say) say(line);
  };

  announce(fmt::format("rate check of test '{}': {} packings at preload x{:g}, loading x{:g} (the job's)", test.name,
                       seeds, base_preload, base_loading));
  const std::vector<GridCurve> base = run(base_preload, base_loading);
  result.baseline = compare(base, base, base_preload, base_loading);
  for (const GridCurve& c : base)
    if (!c.failure.empty()) throw std::runtime_error("rate check: a run at the job's speed-ups failed: " + c.failure);
  // The packing band: the standard deviation between packings at each grid point, pooled.
  {
    double sum_var = 0, peak_var = 0;
    const std::size_t points = base.front().displacement_m.size();
    for (std::size_t g = 0; g < points; ++g) {
      double mean = 0, var = 0;
      for (const auto& c : base) mean += c.displacement_m[g] / static_cast<double>(seeds);
      for (const auto& c : base) var += std::pow(c.displacement_m[g] - mean, 2) / static_cast<double>(seeds - 1);
      sum_var += var;
    }
    double peak_mean = 0;
    for (const auto& c : base) peak_mean += c.peak_travel_m / static_cast<double>(seeds);
    for (const auto& c : base) peak_var += std::pow(c.peak_travel_m - peak_mean, 2) / static_cast<double>(seeds - 1);
    result.band_rms_m = std::sqrt(sum_var / static_cast<double>(points));
    result.peak_travel_band_m = std::sqrt(peak_var);
  }
  announce(fmt::format("packing band: {:.3f} mm (RMS over the grid), peak travel {:.3f} mm; {:.0f} steps a run",
                       1e3 * result.band_rms_m, 1e3 * result.peak_travel_band_m, result.baseline.mean_steps));

  const auto judge = [&](RateCheckRow row) {
    row.passes = row.failures.empty() && std::isfinite(row.shift_rms_m) &&
                 row.shift_rms_m <= settings.tolerance * result.band_rms_m;
    announce(fmt::format("preload x{:g}, loading x{:g}: shift {:.3f} mm = {:.2f} of the band, {:.0f} steps: {}",
                         row.preload_speedup, row.piston_speedup, 1e3 * row.shift_rms_m,
                         row.shift_rms_m / result.band_rms_m, row.mean_steps,
                         row.passes ? "passes" : (row.failures.empty() ? "moves the curve" : "a run failed")));
    result.rows.push_back(row);
    return row.passes;
  };
  // Factors in increasing order; the recommendation is the largest one below which every factor
  // tried passed too (a failing smaller factor means the verdicts are not yet above the chaos).
  const auto scan = [&](std::vector<double> factors, bool preload) {
    std::sort(factors.begin(), factors.end());
    double best = 1;
    bool all_passed = true;
    for (double f : factors) {
      const double p = preload ? base_preload * f : base_preload, l = preload ? base_loading : base_loading * f;
      const bool passed = judge(compare(base, run(p, l), p, l));
      all_passed = all_passed && passed;
      if (all_passed) best = f;
    }
    return best;
  };
  const double best_preload = base_preload * scan(settings.preload_factors, true);
  const double best_loading = base_loading * scan(settings.loading_factors, false);
  result.recommended_preload_speedup = best_preload;
  result.recommended_piston_speedup = best_loading;
  // Two passing changes need not pass together: the combination is run before it is advised.
  if (best_preload != base_preload && best_loading != base_loading) {
    RateCheckRow both = compare(base, run(best_preload, best_loading), best_preload, best_loading);
    both.confirmation = true;
    if (!judge(both)) {
      // Keep the one of the two that saves more steps on its own.
      const auto steps_of = [&](double p, double l) {
        for (const auto& r : result.rows)
          if (r.preload_speedup == p && r.piston_speedup == l && !r.confirmation) return r.mean_steps;
        return result.baseline.mean_steps;
      };
      if (steps_of(best_preload, base_loading) <= steps_of(base_preload, best_loading))
        result.recommended_piston_speedup = base_loading;
      else
        result.recommended_preload_speedup = base_preload;
    }
  }
  result.recommended_approach_speedup =
      approach_speedup_for(base_approach, base_preload, result.recommended_preload_speedup);
  double recommended_steps = result.baseline.mean_steps;
  for (const auto& r : result.rows)
    if (r.passes && r.preload_speedup == result.recommended_preload_speedup &&
        r.piston_speedup == result.recommended_piston_speedup)
      recommended_steps = r.mean_steps;
  result.steps_saved_fraction = 1 - recommended_steps / result.baseline.mean_steps;
  result.simulations_run = evaluator.simulations_run();
  result.cache_hits = evaluator.cache_hits();
  return result;
}

nlohmann::json RateCheckResult::to_json() const {
  nlohmann::json rows_json = nlohmann::json::array();
  const auto row_json = [](const RateCheckRow& r) {
    return nlohmann::json{{"preload_speedup", r.preload_speedup},
                          {"piston_speedup", r.piston_speedup},
                          {"mean_steps", r.mean_steps},
                          {"mean_wall_time_s", r.mean_wall_time_s},
                          {"shift_rms_m", r.shift_rms_m},
                          {"peak_travel_shift_m", r.peak_travel_shift_m},
                          {"passes", r.passes},
                          {"confirmation", r.confirmation},
                          {"failures", r.failures}};
  };
  for (const auto& r : rows) rows_json.push_back(row_json(r));
  return {{"test", test_name},
          {"seeds", seeds},
          {"band_rms_m", band_rms_m},
          {"peak_travel_band_m", peak_travel_band_m},
          {"baseline", row_json(baseline)},
          {"candidates", rows_json},
          {"recommended",
           {{"preload_speedup", recommended_preload_speedup},
            {"piston_speedup", recommended_piston_speedup},
            {"approach_speedup", recommended_approach_speedup}}},
          {"steps_saved_fraction", steps_saved_fraction},
          {"simulations_run", simulations_run},
          {"cache_hits", cache_hits}};
}

std::string format_rate_check(const RateCheckResult& r) {
  std::string out = fmt::format("rate check of test '{}' on {} packings: band {:.3f} mm RMS, peak travel band {:.3f} mm\n",
                                r.test_name, r.seeds.size(), 1e3 * r.band_rms_m, 1e3 * r.peak_travel_band_m);
  out += fmt::format("{:>9} {:>9} {:>10} {:>9} {:>11} {:>12}  {}\n", "preload", "loading", "steps", "wall_s",
                     "shift_mm", "shift/band", "verdict");
  const auto line = [&](const RateCheckRow& row, const std::string& verdict) {
    out += fmt::format("{:>9g} {:>9g} {:>10.0f} {:>9.1f} {:>11.3f} {:>12.2f}  {}\n", row.preload_speedup,
                       row.piston_speedup, row.mean_steps, row.mean_wall_time_s, 1e3 * row.shift_rms_m,
                       row.shift_rms_m / r.band_rms_m, verdict);
  };
  line(r.baseline, "the job's");
  for (const auto& row : r.rows)
    line(row, (row.passes ? "passes" : row.failures.empty() ? "moves the curve" : "failed: " + row.failures.front()) +
                  (row.confirmation ? " (both together)" : ""));
  out += fmt::format("recommended [numerics]: preload_speedup = {:g}, piston_speedup = {:g}{} ({:.0f} % fewer steps a run)\n",
                     r.recommended_preload_speedup, r.recommended_piston_speedup,
                     r.recommended_approach_speedup > 0
                         ? fmt::format(", approach_speedup = {:.3g} (the approach at the job's speed)", r.recommended_approach_speedup)
                         : "",
                     100 * r.steps_saved_fraction);
  out += fmt::format("{} simulations run, {} from the cache\n", r.simulations_run, r.cache_hits);
  return out;
}

}  // namespace graincal
