#include "study/calibration.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <fstream>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "analysis/identifiability.hpp"
#include "core/run_folder.hpp"
#include "core/scenario_json.hpp"
#include "numerics/optimize.hpp"

namespace graincal {
namespace fs = std::filesystem;

FitProblem::FitProblem(const CalibrationJob& job, Evaluator& evaluator, ScenarioAdjust adjust)
    : job_(job), evaluator_(evaluator), space_(job.free), adjust_(std::move(adjust)) {}

Scenario replicate_scenario(const Scenario& base, const ParameterSpace& space, const std::vector<double>& physical,
                            const ScenarioAdjust& adjust, std::uint32_t packing_seed, std::uint32_t perturbation) {
  Scenario s = space.apply(base, physical);
  if (adjust) adjust(s);
  s.packing_seed = packing_seed;
  s.perturbation = perturbation;
  return s;
}

std::vector<Scenario> replicate_scenarios(const CalibrationJob& job, const ParameterSpace& space,
                                          const std::vector<double>& physical, const ScenarioAdjust& adjust) {
  std::vector<Scenario> out;
  for (const auto& test : job.tests)
    for (std::uint32_t seed : job.packing_seeds)
      for (int r = 0; r < test.scenario.numerics.perturbation_replicates; ++r)
        out.push_back(replicate_scenario(test.scenario, space, physical, adjust, seed, static_cast<std::uint32_t>(r)));
  return out;
}

std::vector<Scenario> FitProblem::scenarios(const std::vector<double>& unit_x) const {
  return replicate_scenarios(job_, space_, space_.to_physical(unit_x), adjust_);
}

std::vector<Evaluation> FitProblem::evaluate(const std::vector<std::vector<double>>& unit_points) {
  // One batch: every point x test x seed, so that the evaluator can run them all in parallel.
  std::vector<Scenario> scenarios;
  for (const auto& unit_x : unit_points) {
    const auto point = this->scenarios(unit_x);
    scenarios.insert(scenarios.end(), point.begin(), point.end());
  }
  const auto outcomes = evaluator_.run_all(scenarios);
  std::vector<Evaluation> out;
  std::size_t k = 0;
  for (const auto& unit_x : unit_points) {
    Evaluation e;
    e.unit_x = unit_x;
    e.physical = space_.to_physical(unit_x);
    e.replicates.resize(job_.tests.size());
    bool every_test_has_one = true;
    for (std::size_t t = 0; t < job_.tests.size(); ++t) {
      const auto replicates = static_cast<std::size_t>(job_.tests[t].scenario.numerics.perturbation_replicates);
      for (std::size_t s = 0; s < job_.packing_seeds.size() * replicates; ++s, ++k) {
        e.simulation_keys.push_back(outcomes[k].key);
        if (outcomes[k].result) e.replicates[t].push_back(*outcomes[k].result);
        else e.failures.push_back(fmt::format("{} seed {} replicate {}: {} ({})", job_.tests[t].name,
                                              job_.packing_seeds[s / replicates], s % replicates,
                                              outcomes[k].result.error().message, to_string(outcomes[k].result.error().kind)));
      }
      every_test_has_one = every_test_has_one && !e.replicates[t].empty();
    }
    if (every_test_has_one) {
      e.detail = evaluate_objective(job_.tests, e.replicates, job_.objective);
      e.objective = e.detail.value;
      e.nrmse = e.detail.nrmse;
    } else {
      // A failed parameter set is reported and scored as very bad; the fit goes on.
      e.failed = true;
      e.objective = kFailurePenalty;
      e.nrmse = std::sqrt(kFailurePenalty);
    }
    out.push_back(std::move(e));
  }
  return out;
}

namespace {

std::string describe(const ParameterSpace& space, const std::vector<double>& physical) {
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < space.size(); ++k)
    parts.push_back(fmt::format("{}={:.4g}", space.parameters()[k].name, physical[k]));
  return fmt::format("{}", fmt::join(parts, " "));
}

nlohmann::json evaluation_json(const Evaluation& e, int index) {
  return {{"index", index},     {"unit_x", e.unit_x},   {"parameters", e.physical}, {"objective", e.objective},
          {"nrmse", e.nrmse},   {"failed", e.failed},   {"failures", e.failures},   {"simulations", e.simulation_keys},
          {"seed_scatter_nrmse", e.failed ? 0.0 : e.detail.seed_scatter_nrmse}};
}

// Lag-1 autocorrelation of a residual vector, for the effective sample size
// n_eff = n (1 - rho) / (1 + rho) of an AR(1) sequence (Bayley & Hammersley 1946).
double lag1_autocorrelation(const std::vector<double>& r) {
  if (r.size() < 3) return 0;
  double mean = 0;
  for (double v : r) mean += v;
  mean /= static_cast<double>(r.size());
  double num = 0, den = 0;
  for (std::size_t k = 0; k < r.size(); ++k) {
    den += (r[k] - mean) * (r[k] - mean);
    if (k > 0) num += (r[k] - mean) * (r[k - 1] - mean);
  }
  return den > 0 ? std::clamp(num / den, -0.99, 0.99) : 0;
}

}  // namespace

Eigen::MatrixXd residual_covariance(const Evaluation& best) {
  const auto& r0 = best.detail.residuals;
  const auto n = static_cast<Eigen::Index>(r0.size());
  // The measured curve is one packing among many, so its noise is the seed-to-seed scatter
  // (covariance S over replicates, times 1 + 1/n for the mean curve fitted), plus a floor
  // from the misfit left at the optimum, inflated for the autocorrelation of residuals
  // along the curve.
  const auto& reps = best.detail.replicate_residuals;
  Eigen::MatrixXd sigma = Eigen::MatrixXd::Zero(n, n);
  if (reps.size() > 1) {
    Eigen::MatrixXd dev(n, static_cast<Eigen::Index>(reps.size()));
    for (std::size_t s = 0; s < reps.size(); ++s)
      for (Eigen::Index i = 0; i < n; ++i) dev(i, static_cast<Eigen::Index>(s)) = reps[s][i] - r0[i];
    sigma = dev * dev.transpose() / static_cast<double>(reps.size() - 1) * (1.0 + 1.0 / static_cast<double>(reps.size()));
  }
  // The floor is taken over the curve points; a scalar residual (a measured K) has a scale
  // of its own and gets its own floor: its seed variance or its misfit, whichever is larger.
  const auto& scalars = best.detail.scalar_residuals;
  const auto is_scalar = [&](Eigen::Index i) {
    return std::find(scalars.begin(), scalars.end(), static_cast<std::size_t>(i)) != scalars.end();
  };
  std::vector<double> curve;
  double seed_variance = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!is_scalar(i)) {
      curve.push_back(r0[i]);
      seed_variance += sigma(i, i);
    }
  double mean_square = 0;
  for (double v : curve) mean_square += v * v;
  mean_square /= std::max<double>(1, static_cast<double>(curve.size()));
  seed_variance /= std::max<double>(1, static_cast<double>(curve.size()));
  const double rho = lag1_autocorrelation(curve);
  const double inflation = (1 + rho) / (1 - rho);
  // With few seeds S has low rank (one direction for two seeds) while the measured packing
  // may deviate in any other: the floor is at least the mean per-point seed variance.
  for (Eigen::Index i = 0; i < n; ++i) {
    const double floor = is_scalar(i) ? std::max(sigma(i, i), r0[i] * r0[i]) : std::max(mean_square, seed_variance) * inflation;
    sigma(i, i) += std::max(floor, 1e-12);
  }
  return sigma;
}

LocalIdentifiability local_identifiability(FitProblem& problem, const Evaluation& best) {
  // Jacobian of the residuals by central differences on the same packing seeds.
  const ParameterSpace& space = problem.space();
  const std::size_t k = space.size();
  const double h = problem.job().optimizer.jacobian_step;
  std::vector<std::vector<double>> points;
  std::vector<double> steps(k);
  for (std::size_t p = 0; p < k; ++p) {
    auto plus = best.unit_x, minus = best.unit_x;
    plus[p] = std::min(1.0, plus[p] + h);
    minus[p] = std::max(0.0, minus[p] - h);
    steps[p] = plus[p] - minus[p];
    points.push_back(plus);
    points.push_back(minus);
  }
  LocalIdentifiability out;
  out.evaluations = problem.evaluate(points);
  const auto& r0 = best.detail.residuals;
  const auto n = static_cast<Eigen::Index>(r0.size());
  out.jacobian = Eigen::MatrixXd::Zero(n, static_cast<Eigen::Index>(k));
  out.jacobian_ok = !best.failed;
  for (std::size_t p = 0; p < k; ++p) {
    const auto& plus = out.evaluations[2 * p];
    const auto& minus = out.evaluations[2 * p + 1];
    if (plus.failed || minus.failed || plus.detail.residuals.size() != r0.size() ||
        minus.detail.residuals.size() != r0.size()) {
      out.jacobian_ok = false;
      continue;
    }
    for (Eigen::Index i = 0; i < n; ++i)
      out.jacobian(i, static_cast<Eigen::Index>(p)) = (plus.detail.residuals[i] - minus.detail.residuals[i]) / steps[p];
  }
  // One Jacobian per common packing replicate, so that the noise in the difference
  // quotient can be told from the response (analyse_identifiability); only when every
  // replicate ran at every point, else the replicates no longer pair up.
  const std::size_t replicates = best.detail.replicate_residuals.size();
  const auto complete = [&](const Evaluation& e) {
    if (e.failed || e.detail.replicate_residuals.size() != replicates) return false;
    return std::all_of(e.detail.replicate_residuals.begin(), e.detail.replicate_residuals.end(),
                       [&](const auto& r) { return r.size() == r0.size(); });
  };
  if (out.jacobian_ok && replicates > 1 && std::all_of(out.evaluations.begin(), out.evaluations.end(), complete)) {
    for (std::size_t s = 0; s < replicates; ++s) {
      Eigen::MatrixXd js(n, static_cast<Eigen::Index>(k));
      for (std::size_t p = 0; p < k; ++p)
        for (Eigen::Index i = 0; i < n; ++i)
          js(i, static_cast<Eigen::Index>(p)) = (out.evaluations[2 * p].detail.replicate_residuals[s][i] -
                                                 out.evaluations[2 * p + 1].detail.replicate_residuals[s][i]) /
                                                steps[p];
      out.replicate_jacobians.push_back(std::move(js));
    }
  }
  std::vector<std::string> names;
  for (const auto& p : space.parameters()) names.push_back(p.name);
  if (out.jacobian_ok) {
    out.residual_covariance = residual_covariance(best);
    out.result = analyse_identifiability(out.jacobian, out.replicate_jacobians, out.residual_covariance,
                                         IdentifiabilitySettings{});
    out.json = as_json(out.result, names);
  }
  out.json["jacobian_complete"] = out.jacobian_ok;
  out.json["replicate_jacobians"] = out.replicate_jacobians.size();
  out.json["residual_lag1_autocorrelation"] = best.failed ? 0.0 : lag1_autocorrelation(r0);
  return out;
}

void require_measurements(const CalibrationJob& job) {
  for (const auto& test : job.tests)
    if (test.measured.size() == 0)
      throw ConfigError(fmt::format("{}: test '{}' has no measurement (a job without measurements only runs "
                                    "`calib diagnose --selfcheck`)",
                                    job.source_path.string(), test.name));
}

CalibrationResult calibrate(const CalibrationJob& job, Evaluator& evaluator, ProgressBoard& board) {
  require_measurements(job);
  const auto start = std::chrono::steady_clock::now();
  FitProblem problem(job, evaluator);
  const ParameterSpace& space = problem.space();
  CalibrationResult result;
  fs::create_directories(job.run_dir);
  const fs::path journal = job.run_dir / "journal.jsonl";
  append_line(journal,
              nlohmann::json{{"event", "start"}, {"job", job.name}, {"time", static_cast<long>(std::time(nullptr))}}.dump());
  board.set_plan(job.optimizer.max_evaluations);
  board.message(fmt::format("fitting {} parameter(s) to {} test(s), {} packing seed(s) each, {} simulations at once{}",
                            space.size(), job.tests.size(), job.packing_seeds.size(), simulations_at_once(job),
                            job.executor.kind == ExecutorSettings::Kind::slurm ? " (Slurm jobs)" : ""));

  int index = 0;
  double best = 0;
  // Every evaluation, whichever optimizer asked for it, is journalled and shown.
  const auto record = [&](Evaluation e) {
    ++index;
    const bool is_best = index == 1 || e.objective < best;
    if (is_best) {
      best = e.objective;
      result.best = e;
    }
    append_line(journal, evaluation_json(e, index).dump());
    for (const auto& f : e.failures) board.message("run failed, calibration goes on: " + f);
    board.evaluation_done(index, e.nrmse, describe(space, e.physical), is_best);
    result.history.push_back(std::move(e));
  };
  Objective objective;
  objective.residuals = [&](const std::vector<std::vector<double>>& points) {
    std::vector<std::vector<double>> out;
    for (auto& e : problem.evaluate(points)) {
      out.push_back(e.failed ? std::vector<double>{} : e.detail.residuals);
      record(std::move(e));
    }
    return out;
  };
  objective.scalar = [&](const std::vector<double>& unit_x) {
    Evaluation e = problem.evaluate({unit_x}).front();
    const double value = e.objective;
    record(std::move(e));
    return value;
  };
  result.optimization = optimize(objective, space.start_unit(), job.optimizer);
  // A polished least-squares estimate (the last evaluation) is the estimate; see least_squares.hpp.
  if (result.optimization.polished && !result.history.back().failed) result.best = result.history.back();
  board.message(fmt::format("optimizer stopped: {} after {} evaluations", result.optimization.stop_reason,
                            result.optimization.evaluations));

  board.message(fmt::format("uncertainty: {} Jacobian evaluations around the optimum", 2 * space.size()));
  LocalIdentifiability local = local_identifiability(problem, result.best);
  for (auto& e : local.evaluations) {
    append_line(journal, evaluation_json(e, ++index).dump());
    for (const auto& f : e.failures) board.message("run failed, calibration goes on: " + f);
    result.history.push_back(std::move(e));
  }
  result.identifiability = local.json;
  const bool jacobian_ok = local.jacobian_ok;
  const IdentifiabilityResult& id = local.result;
  const std::size_t k = space.size();

  for (std::size_t p = 0; p < k; ++p) {
    ParameterEstimate est;
    est.name = space.parameters()[p].name;
    est.value = result.best.physical[p];
    const double se = jacobian_ok ? id.standard_error(static_cast<Eigen::Index>(p)) : INFINITY;
    est.standard_error_unit = se;
    auto lo = result.best.unit_x, hi = result.best.unit_x;
    lo[p] = std::isfinite(se) ? lo[p] - 1.96 * se : -1e9;
    hi[p] = std::isfinite(se) ? hi[p] + 1.96 * se : 1e9;
    // The interval is symmetric in the search coordinate (log G for a log-scaled G),
    // then clipped to the bounds.
    est.lower_95 = space.to_physical(lo)[p];
    est.upper_95 = space.to_physical(hi)[p];
    est.identifiable = jacobian_ok && id.parameters[p].identifiable;
    est.reason = jacobian_ok ? id.parameters[p].reason : "the Jacobian could not be computed (a run failed)";
    est.suggestion = suggest_extra_test(est.name).value_or("");
    if (est.identifiable) est.suggestion.clear();
    // Within 0.1 % of the unit box of a bound: the search stopped there, not at an optimum
    // inside, and the interval is clipped by it.
    const double u = result.best.unit_x[p];
    est.at_bound = u <= kAtBoundUnit || u >= 1 - kAtBoundUnit;
    if (est.at_bound)
      result.warnings.push_back(fmt::format(
          "{} ended at its {} bound {:.4g}: the fit stopped on the bound, not at an optimum inside it; widen the "
          "bound if the value is plausible, or run `calib diagnose` to see whether an effect the model lacks pulls "
          "it there",
          est.name, u <= kAtBoundUnit ? "lower" : "upper", est.value));
    result.parameters.push_back(est);
  }

  for (std::size_t t = 0; t < job.tests.size() && !result.best.replicates.empty(); ++t) {
    result.checks.emplace_back();
    for (const auto& r : result.best.replicates[t]) result.checks.back().push_back(check_run(job.tests[t].scenario, r));
  }
  result.simulations_run = evaluator.simulations_run();
  result.cache_hits = evaluator.cache_hits();
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  append_line(journal, nlohmann::json{{"event", "finished"}, {"best_index", result.optimization.evaluations}}.dump());
  return result;
}

}  // namespace graincal
