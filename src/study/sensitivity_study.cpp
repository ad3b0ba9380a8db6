#include "study/sensitivity_study.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>
#include <utility>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include "numerics/optimize.hpp"
#include "study/calibration.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Mean and sample standard deviation (n - 1) of the finite values; NaN where undefined.
std::pair<double, double> mean_and_std(const std::vector<double>& values) {
  double sum = 0;
  std::size_t n = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++n;
  if (n == 0) return {nan, nan};
  const double mean = sum / static_cast<double>(n);
  if (n < 2) return {mean, nan};
  double ss = 0;
  for (double v : values)
    if (std::isfinite(v)) ss += (v - mean) * (v - mean);
  return {mean, std::sqrt(ss / static_cast<double>(n - 1))};
}

// nrmse of each replicate's own residuals: the objective is value = sum r^2 and
// nrmse = sqrt(value / W), so the total weight W = value / nrmse^2 (fit/objective.hpp).
std::vector<double> replicate_nrmse(const Evaluation& e) {
  std::vector<double> out;
  if (e.failed || !(e.nrmse > 0)) return out;
  const double total_weight = e.objective / (e.nrmse * e.nrmse);
  for (const auto& r : e.detail.replicate_residuals) {
    double ss = 0;
    for (double v : r) ss += v * v;
    out.push_back(std::sqrt(ss / total_weight));
  }
  return out;
}

StudyPoint summarise(const Evaluation& e, const CalibrationJob& job, const ParameterSpace& space,
                     const std::vector<ObservableColumn>& columns) {
  StudyPoint p;
  p.unit_x = e.unit_x;
  p.physical = e.physical;
  p.failed = e.failed;
  for (const auto& c : columns) {
    std::vector<double> values;
    if (c.kind == ObservableKind::fit) {
      // The objective's nrmse is that of the mean curve, not the mean of replicate nrmse;
      // the scatter is that of the replicates' own nrmse.
      p.mean.push_back(e.failed ? nan : e.nrmse);
      p.seed_std.push_back(mean_and_std(replicate_nrmse(e)).second);
      continue;
    }
    const Scenario scenario = space.apply(job.tests[c.test].scenario, e.physical);
    if (c.test < e.replicates.size())
      for (const auto& r : e.replicates[c.test]) values.push_back(replicate_observable(c.observable, r, scenario));
    const auto [mean, sd] = mean_and_std(values);
    p.mean.push_back(mean);
    p.seed_std.push_back(sd);
  }
  return p;
}

std::vector<double> to_unit_center(const CalibrationJob& job, const ParameterSpace& space) {
  const auto& s = *job.sensitivity;
  return s.center.empty() ? space.start_unit() : space.to_unit(s.center);
}

// chi^2 = r^T Sigma^-1 r with Sigma the residual covariance at the center (seed scatter plus
// misfit floor, as for the Fisher matrix), so that the profile threshold chi2_1dof_95 applies.
class ChiSquare {
 public:
  explicit ChiSquare(const Eigen::MatrixXd& sigma) : ldlt_(sigma) {}
  double operator()(const Evaluation& e) const {
    if (e.failed || static_cast<Eigen::Index>(e.detail.residuals.size()) != ldlt_.rows()) return kFailedChi2;
    const Eigen::Map<const Eigen::VectorXd> r(e.detail.residuals.data(), static_cast<Eigen::Index>(e.detail.residuals.size()));
    return r.dot(ldlt_.solve(r));
  }
  static constexpr double kFailedChi2 = 1e12;

 private:
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
};

void run_profile(const CalibrationJob& job, FitProblem& problem, ProgressBoard& board, SensitivityReport& report,
                 const std::function<std::vector<Evaluation>(const std::vector<std::vector<double>>&)>& evaluate) {
  const auto& settings = *job.sensitivity;
  const ParameterSpace& space = problem.space();
  const std::vector<double> center = to_unit_center(job, space);
  const Evaluation best = evaluate({center}).front();
  if (best.failed) throw std::runtime_error("the center point failed: " + fmt::format("{}", fmt::join(best.failures, "; ")));
  board.message(fmt::format("identifiability: {} Jacobian evaluations at the center", 2 * space.size()));
  LocalIdentifiability local = local_identifiability(problem, best);
  report.identifiability_json = local.json;
  if (local.jacobian_ok) report.identifiability = local.result;
  const Eigen::MatrixXd sigma = local.jacobian_ok ? local.residual_covariance : residual_covariance(best);
  const ChiSquare chi2_of(sigma);
  const ScalarObjective chi2 = [&](const std::vector<double>& unit_x) { return chi2_of(evaluate({unit_x}).front()); };

  // Without re-optimisation the profiles visit exactly these points: run them as one batch
  // so that they run in parallel; the profile's own calls are then cache hits.
  const std::vector<double> grid = even_axis(settings.profile_points);
  if (!settings.reoptimize) {
    std::vector<std::vector<double>> batch;
    for (std::size_t p = 0; p < space.size(); ++p)
      for (double g : grid) {
        auto u = center;
        u[p] = g;
        batch.push_back(u);
      }
    board.message(fmt::format("profile likelihood: {} points", batch.size()));
    evaluate(batch);
  }
  InnerOptimizer inner;
  if (settings.reoptimize) {
    OptimizerSettings o = job.optimizer;
    o.max_evaluations = settings.reoptimize_evaluations;
    // The inner fit minimises the scalar chi^2 (for "lm": BOBYQA).
    inner = [o](const ScalarObjective& f, const std::vector<double>& x0) { return optimize({{}, f}, x0, o); };
  }
  for (std::size_t p = 0; p < space.size(); ++p) {
    ProfileReport pr;
    pr.parameter = space.parameters()[p].name;
    pr.profile = profile_likelihood(chi2, center, p, grid, inner);
    const auto physical_at = [&](double u) {
      auto x = center;
      x[p] = u;
      return space.to_physical(x)[p];
    };
    for (double g : pr.profile.grid) pr.grid_physical.push_back(physical_at(g));
    pr.chi2 = pr.profile.chi2;
    pr.lower_physical = physical_at(pr.profile.lower);
    pr.upper_physical = physical_at(pr.profile.upper);
    report.profiles.push_back(std::move(pr));
  }
}

}  // namespace

std::vector<ObservableColumn> study_columns(const CalibrationJob& job) {
  std::vector<std::string> names = job.sensitivity ? job.sensitivity->observables : std::vector<std::string>{};
  if (names.empty())
    for (const auto& o : sensitivity_observables()) names.push_back(o.name);
  std::vector<ObservableColumn> out;
  for (const auto& name : names) {
    const auto info = find_observable(name);
    if (!info) throw std::invalid_argument("unknown observable '" + name + "'");
    if (info->kind == ObservableKind::fit) {
      out.push_back({name, name, 0, info->kind});
      continue;
    }
    for (std::size_t t = 0; t < job.tests.size(); ++t)
      out.push_back({job.tests.size() > 1 ? job.tests[t].name + ":" + name : name, name, t, info->kind});
  }
  return out;
}

SensitivityReport run_sensitivity(const CalibrationJob& job, Evaluator& evaluator, ProgressBoard& board) {
  if (!job.sensitivity) throw std::invalid_argument("the job has no [sensitivity] section");
  const auto start = std::chrono::steady_clock::now();
  const SensitivitySettings& settings = *job.sensitivity;
  FitProblem problem(job, evaluator);
  const ParameterSpace& space = problem.space();
  SensitivityReport report;
  report.method = settings.method;
  for (const auto& p : space.parameters()) {
    report.parameters.push_back(p.name);
    report.scales.push_back(p.scale);
  }
  report.columns = study_columns(job);
  report.packing_varies = !job.tests.front().scenario.numerics.fill.fill_with_reference_material;

  // Every evaluation goes through here, so that each design point is recorded once.
  int index = 0;
  const auto evaluate = [&](const std::vector<std::vector<double>>& unit_points) {
    auto evaluations = problem.evaluate(unit_points);
    for (const auto& e : evaluations) {
      report.points.push_back(summarise(e, job, space, report.columns));
      for (const auto& f : e.failures) board.message("run failed, the study goes on: " + f);
      board.evaluation_done(++index, e.nrmse, fmt::format("{}", fmt::join(e.physical, " ")), false);
    }
    return evaluations;
  };
  const BatchModel model = [&](const std::vector<std::vector<double>>& unit_points) {
    std::vector<std::vector<double>> out;
    const std::size_t first = report.points.size();
    evaluate(unit_points);
    for (std::size_t i = first; i < report.points.size(); ++i) out.push_back(report.points[i].mean);
    return out;
  };

  const std::size_t k = space.size();
  board.message(fmt::format("sensitivity ({}) of {} observable column(s) to {} parameter(s), {} packing seed(s)",
                            settings.method, report.columns.size(), k, job.packing_seeds.size()));
  if (settings.method == "oat") {
    report.oat = oat_derivatives(model, to_unit_center(job, space), settings.step_unit);
  } else if (settings.method == "morris") {
    report.morris = morris(model, k, settings.trajectories, settings.levels, settings.seed);
  } else if (settings.method == "sobol") {
    report.sobol = sobol(model, k, settings.base_samples, settings.seed, settings.bootstrap);
  } else if (settings.method == "grid") {
    if (!settings.axes.empty()) {
      std::vector<std::vector<double>> axes;
      for (std::size_t n : settings.axes) axes.push_back(even_axis(n));
      report.grid = grid_sweep(model, axes);
    } else {
      std::vector<std::vector<double>> unit;
      for (const auto& physical : settings.points) unit.push_back(space.to_unit(physical));
      report.grid = grid_sweep_points(model, unit);
    }
  } else if (settings.method == "profile") {
    run_profile(job, problem, board, report, evaluate);
  } else {
    throw std::invalid_argument("unknown sensitivity method '" + settings.method + "'");
  }

  for (std::size_t j = 0; j < report.columns.size(); ++j) {
    std::vector<double> sds;
    for (const auto& p : report.points)
      if (std::isfinite(p.seed_std[j])) sds.push_back(p.seed_std[j]);
    if (sds.empty()) {
      report.seed_scatter.push_back(nan);
      continue;
    }
    std::nth_element(sds.begin(), sds.begin() + static_cast<std::ptrdiff_t>(sds.size() / 2), sds.end());
    report.seed_scatter.push_back(sds[sds.size() / 2]);
  }
  report.simulations_run = evaluator.simulations_run();
  report.cache_hits = evaluator.cache_hits();
  report.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace graincal
