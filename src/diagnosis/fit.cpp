#include "diagnosis/diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include <Eigen/Dense>

#include "diagnosis/effects/registry.hpp"
#include "diagnosis/observer.hpp"
#include "diagnosis/stages/stages.hpp"
#include "numerics/optimize.hpp"

// The search of one model fit: the scan of an effect's parameter, least squares (or NLopt)
// and the parameters' uncertainty at the optimum.
namespace graincal::diagnosis {

std::vector<ResidualEntry> residuals_at(const DiagnosisModel& model, const TestSet& measured,
                                        const std::vector<std::string>& effects, const ParamValues& values,
                                        const SegmentSettings& segments) {
  return compute_residuals(predict_with_effects(model, values, effects), measured, segments);
}

std::size_t count_residuals(const std::vector<ResidualEntry>& r, const Keep& keep) {
  return static_cast<std::size_t>(std::count_if(r.begin(), r.end(), keep));
}

double rms_gap(const std::vector<ResidualEntry>& r, const Keep& keep) {
  const std::size_t n = count_residuals(r, keep);
  return n ? std::sqrt(weighted_sum_of_squares(r, keep) / static_cast<double>(n)) : 0;
}

namespace {

std::vector<ParamSpec> free_parameters(const DiagnosisModel& model, const std::vector<std::string>& effects) {
  std::vector<ParamSpec> specs = model.baseline_parameters();
  for (const auto& name : effects)
    for (const auto& p : find_effect(name).parameters) specs.push_back(p);
  return specs;
}

ParamValues values_at(const std::vector<ParamSpec>& specs, const std::vector<double>& unit_x) {
  ParamValues v;
  for (std::size_t i = 0; i < specs.size(); ++i) v[specs[i].name] = from_unit(specs[i], unit_x[i]);
  return v;
}

std::vector<double> weighted_residuals(const DiagnosisModel& model, const TestSet& measured,
                                       const std::vector<std::string>& effects, const ParamValues& values,
                                       const Keep& keep, const SegmentSettings& segments) {
  std::vector<double> out;
  for (const auto& e : residuals_at(model, measured, effects, values, segments))
    if (keep(e)) out.push_back(std::sqrt(e.weight) * e.value);
  return out;
}

// See CandidateStageSettings::scan_steps_baseline. grid[0] is the start; the baseline parameters

int add_baseline_step_points(const DiagnosisModel& model, const TestSet& measured,
                             const std::vector<std::string>& effects, const std::vector<ParamSpec>& free,
                             std::size_t baseline_count, const Keep& keep, const DiagnosisSettings& settings,
                             std::vector<std::vector<double>>& grid, std::vector<ParamValues>& batch) {
  if (baseline_count == 0 || grid.size() < 2) return 0;
  const auto residuals = [&](const ParamValues& v) {
    return weighted_residuals(model, measured, effects, v, keep, settings.segments);
  };
  const std::vector<double> r0 = residuals(batch[0]);
  const auto m = static_cast<Eigen::Index>(r0.size());
  const double h = std::max(settings.jacobian_step, 1e-6);
  std::vector<ParamValues> jacobian_points;
  std::vector<double> steps;
  for (std::size_t i = 0; i < baseline_count; ++i) {
    auto u = grid[0];
    steps.push_back(u[i] + h <= 1 ? h : -h);
    u[i] += steps.back();
    jacobian_points.push_back(values_at(free, u));
  }
  prefetch_with_effects(model, jacobian_points, effects);
  Eigen::MatrixXd jacobian(m, static_cast<Eigen::Index>(baseline_count));
  for (std::size_t i = 0; i < baseline_count; ++i) {
    const std::vector<double> ri = residuals(jacobian_points[i]);
    if (static_cast<Eigen::Index>(ri.size()) != m) return static_cast<int>(baseline_count);
    for (Eigen::Index row = 0; row < m; ++row)
      jacobian(row, static_cast<Eigen::Index>(i)) = (ri[static_cast<std::size_t>(row)] - r0[static_cast<std::size_t>(row)]) / steps[i];
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver(jacobian);
  std::vector<std::vector<double>> added;
  std::vector<ParamValues> added_values;
  for (std::size_t g = 1; g < grid.size(); ++g) {
    const std::vector<double> rg = residuals(batch[g]);
    if (static_cast<Eigen::Index>(rg.size()) != m) continue;
    const Eigen::VectorXd delta = solver.solve(-Eigen::Map<const Eigen::VectorXd>(rg.data(), m));
    // A step longer than a third of the box leaves the linear model: shorten it.
    const double longest = delta.cwiseAbs().maxCoeff();
    const double scale = longest > 1.0 / 3.0 ? (1.0 / 3.0) / longest : 1.0;
    auto u = grid[g];
    for (std::size_t i = 0; i < baseline_count; ++i)
      u[i] = std::clamp(u[i] + scale * delta(static_cast<Eigen::Index>(i)), 0.0, 1.0);
    added.push_back(u);
    added_values.push_back(values_at(free, u));
  }
  prefetch_with_effects(model, added_values, effects);
  grid.insert(grid.end(), added.begin(), added.end());
  batch.insert(batch.end(), added_values.begin(), added_values.end());
  return static_cast<int>(baseline_count + added.size());
}

// The scan's contribution to the progress: its three largest features.
std::vector<std::pair<std::string, double>> largest_parts(const std::vector<ResidualEntry>& r, const Keep& keep) {
  std::map<std::string, double> by_feature;
  for (const auto& e : r)
    if (keep(e)) by_feature[e.feature] += e.weight * e.value * e.value;
  std::vector<std::pair<double, std::string>> parts;
  for (const auto& [feature, part] : by_feature) parts.emplace_back(part, feature);
  std::sort(parts.rbegin(), parts.rend());
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, parts.size()); ++i) out.emplace_back(parts[i].second, parts[i].first);
  return out;
}

}  // namespace

FitResult fit_model(const DiagnosisModel& model, const TestSet& measured, const std::vector<std::string>& effects,
                    const ParamValues& start, const Keep& keep, const DiagnosisSettings& settings) {
  FitResult result;
  result.effects = effects;
  result.free_parameters = free_parameters(model, effects);
  std::vector<double> start_unit;
  for (const auto& spec : result.free_parameters) {
    const auto it = start.find(spec.name);
    start_unit.push_back(to_unit(spec, it != start.end() ? it->second : spec.absent));
  }
  int scan_evaluations = 0;
  // The scan's best point away from the absent value is where the descent starts; the absent
  // value (the baseline optimum) stays the fallback: on a chaotic objective the optimum a
  // baseline fit selected scores better than any nearby point of a steep effect, and a
  // difference step from it sees noise (docs/decisions/0002-dem-diagnosis-profile.md).
  std::optional<std::pair<std::vector<double>, double>> absent_point;
  if (settings.candidates.scan_points > 0)
    for (const auto& name : effects) {
      const Effect& effect = find_effect(name);
      if (!(effect.changes_packing || settings.candidates.scan_every_effect) || effect.parameters.empty() ||
          start.count(effect.parameters.front().name))
        continue;
      const auto p = static_cast<std::size_t>(
          std::find_if(result.free_parameters.begin(), result.free_parameters.end(),
                       [&](const ParamSpec& spec) { return spec.name == effect.parameters.front().name; }) -
          result.free_parameters.begin());
      if (p == result.free_parameters.size()) continue;
      const int n = settings.candidates.scan_points;
      // The start itself (the absent value: the baseline optimum) is kept as the fallback, so
      // that a refit never ends above the baseline.
      std::vector<std::vector<double>> grid{start_unit};
      std::vector<ParamValues> batch{values_at(result.free_parameters, start_unit)};
      for (int i = 1; i <= n; ++i) {
        auto u = start_unit;
        u[p] = (i - 0.5) / n;
        grid.push_back(u);
        batch.push_back(values_at(result.free_parameters, u));
      }
      prefetch_with_effects(model, batch, effects);
      scan_evaluations += n;
      if (settings.candidates.scan_steps_baseline)
        scan_evaluations += add_baseline_step_points(model, measured, effects, result.free_parameters,
                                                     model.baseline_parameters().size(), keep, settings, grid, batch);
      double best = std::numeric_limits<double>::infinity();
      const std::vector<double> absent_unit = grid[0];
      for (std::size_t g = 0; g < grid.size(); ++g) {
        const auto r = residuals_at(model, measured, effects, batch[g], settings.segments);
        const double f = weighted_sum_of_squares(r, keep);
        if (settings.observer) {
          ScanPointEvent event{name, g, grid.size(), {}, f, largest_parts(r, keep)};
          for (const auto& spec : result.free_parameters) event.values.emplace_back(spec.name, batch[g].at(spec.name));
          settings.observer->scan_point(event);
        }
        if (g == 0 && !absent_point) {  // the refit's own start; a later effect's grid[0] competes
          absent_point = std::make_pair(absent_unit, f);
          continue;
        }
        if (f < best) {
          best = f;
          start_unit = grid[g];
        }
      }
    }
  // Least squares on sqrt(weight) * residual: its sum of squares is the scalar objective, and
  // LM's large batched difference steps average DEM noise (numerics/least_squares.hpp).
  Objective objective;
  objective.residuals = [&](const std::vector<std::vector<double>>& points) {
    std::vector<ParamValues> batch;
    for (const auto& u : points) batch.push_back(values_at(result.free_parameters, u));
    prefetch_with_effects(model, batch, effects);  // a DEM model runs the batch in parallel
    std::vector<std::vector<double>> out;
    for (const auto& u : points)
      out.push_back(weighted_residuals(model, measured, effects, values_at(result.free_parameters, u), keep,
                                       settings.segments));
    return out;
  };
  objective.scalar = [&](const std::vector<double>& u) {
    const auto r = residuals_at(model, measured, effects, values_at(result.free_parameters, u), settings.segments);
    return weighted_sum_of_squares(r, keep);
  };
  // Every evaluated point is reported (the scan's too, above), with the best of the fit so far.
  std::string fit_label = "baseline";
  for (std::size_t i = 0; i < effects.size(); ++i) fit_label = (i ? fit_label + " + " : "") + effects[i];
  std::size_t scored = 0;
  double best_scored = std::numeric_limits<double>::infinity();
  const auto report = [&](double f) {
    best_scored = std::min(best_scored, f);
    if (settings.observer)
      settings.observer->prediction_scored({fit_label, static_cast<std::size_t>(scan_evaluations) + ++scored,
                                            static_cast<std::size_t>(scan_evaluations + settings.optimizer.max_evaluations),
                                            f, best_scored});
  };
  const auto residuals = objective.residuals;
  objective.residuals = [&, residuals](const std::vector<std::vector<double>>& points) {
    auto out = residuals(points);
    for (const auto& r : out) {
      double f = 0;
      for (double v : r) f += v * v;
      report(f);
    }
    return out;
  };
  const auto scalar = objective.scalar;
  objective.scalar = [&, scalar](const std::vector<double>& u) {
    const double f = scalar(u);
    report(f);
    return f;
  };
  LeastSquaresSettings ls;
  // No regression polish: its point may score above the start, and a candidate refit starts
  // at the baseline optimum, so keeping the best run keeps every candidate at or below it.
  ls.polish = false;
  const OptimizationResult opt = optimize(objective, start_unit, settings.optimizer, ls);
  result.unit_x = opt.best_unit_x;
  result.objective = opt.best_objective;
  if (absent_point && !(result.objective <= absent_point->second)) {
    result.unit_x = absent_point->first;
    result.objective = absent_point->second;
  }
  result.values = values_at(result.free_parameters, result.unit_x);
  result.evaluations = opt.evaluations + scan_evaluations;
  result.residuals = residuals_at(model, measured, effects, result.values, settings.segments);
  return result;
}

// Finite-difference Jacobian of the weighted fitting residuals in unit coordinates, and the
// covariance s^2 (J^T J)^+ with s^2 = RSS / (n - k) inflated by n / n_eff for the residuals'
// autocorrelation (the AR(1) variance-inflation factor, as for n_eff).
std::vector<ParamEstimate> parameter_uncertainty(const DiagnosisModel& model, const TestSet& measured,
                                                 const FitResult& fit, double n_eff,
                                                 const DiagnosisSettings& settings) {
  const auto residual_vector = [&](const std::vector<double>& u) {
    const auto r = residuals_at(model, measured, fit.effects, values_at(fit.free_parameters, u), settings.segments);
    std::vector<double> out;
    for (const auto& e : r) out.push_back(std::sqrt(e.weight) * e.value);
    return out;
  };
  const std::vector<double> r0 = residual_vector(fit.unit_x);
  const auto n = static_cast<Eigen::Index>(r0.size());
  const auto k = static_cast<Eigen::Index>(fit.unit_x.size());
  Eigen::MatrixXd jac(n, k);
  const double h = settings.jacobian_step;
  for (Eigen::Index j = 0; j < k; ++j) {
    std::vector<double> up = fit.unit_x, down = fit.unit_x;
    const auto ju = static_cast<std::size_t>(j);
    up[ju] = std::min(1.0, up[ju] + h);
    down[ju] = std::max(0.0, down[ju] - h);
    const auto ru = residual_vector(up), rd = residual_vector(down);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto iu = static_cast<std::size_t>(i);
      jac(i, j) = (ru[iu] - rd[iu]) / (up[ju] - down[ju]);
    }
  }
  double rss = 0;
  for (double v : r0) rss += v * v;
  const double nn = static_cast<double>(n), kk = static_cast<double>(k);
  const double s2 = rss / std::max(1.0, nn - kk) * (n_eff > 0 ? nn / n_eff : 1.0);
  const Eigen::MatrixXd cov = s2 * (jac.transpose() * jac).completeOrthogonalDecomposition().pseudoInverse();
  std::vector<ParamEstimate> out;
  for (std::size_t j = 0; j < fit.free_parameters.size(); ++j) {
    const ParamSpec& spec = fit.free_parameters[j];
    const double value = fit.values.at(spec.name);
    const auto jj = static_cast<Eigen::Index>(j);
    out.push_back({spec.name, spec.unit, value,
                   unit_sigma_to_physical(spec, value, std::sqrt(std::max(0.0, cov(jj, jj))))});
  }
  return out;
}

}  // namespace graincal::diagnosis
