#include "analysis/diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "analysis/diagnosis_stats.hpp"
#include "analysis/effects/registry.hpp"
#include "fit/least_squares.hpp"

namespace graincal::diagnosis {
namespace {

using Keep = std::function<bool(const ResidualEntry&)>;

const Keep kAll = [](const ResidualEntry&) { return true; };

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

std::vector<ResidualEntry> residuals_at(const DiagnosisModel& model, const TestSet& measured,
                                        const std::vector<std::string>& effects, const ParamValues& values,
                                        const SegmentSettings& segments) {
  return compute_residuals(predict_with_effects(model, values, effects), measured, segments);
}

std::size_t count(const std::vector<ResidualEntry>& r, const Keep& keep) {
  return static_cast<std::size_t>(std::count_if(r.begin(), r.end(), keep));
}

double rms_gap(const std::vector<ResidualEntry>& r, const Keep& keep) {
  const std::size_t n = count(r, keep);
  return n ? std::sqrt(weighted_sum_of_squares(r, keep) / static_cast<double>(n)) : 0;
}

}  // namespace

double excess_gap(const std::vector<ResidualEntry>& r) {
  std::map<std::pair<std::size_t, std::string>, std::pair<double, double>> by_feature;  // misfit, floor
  for (const auto& e : r) {
    auto& [misfit, floor] = by_feature[{e.test, e.feature}];
    misfit += e.weight * e.value * e.value;
    floor += e.weight * e.band * e.band;
  }
  double excess = 0;
  for (const auto& [key, part] : by_feature) excess += std::max(0.0, part.first - part.second);
  return std::sqrt(excess);
}

namespace {

// 1 - after / before; NaN when either is unknown (no hold-out).
double reduction(double before, double after) {
  if (!std::isfinite(before) || !std::isfinite(after)) return std::numeric_limits<double>::quiet_NaN();
  return before > 0 ? 1 - after / before : 0;
}

// Held-out folds: by test (fit all others, predict one) or by branch (fit loading, predict
// unloading). Each fold: which residuals are fitted, which are predicted.
struct Fold {
  Keep fit;
  Keep predict;
};

std::vector<Fold> holdout_folds(const TestSet& measured, HoldoutMode mode, std::string& description) {
  std::vector<Fold> folds;
  if (mode == HoldoutMode::none) {
    description = "none (held-out fits switched off)";
    return folds;
  }
  const bool by_test = mode == HoldoutMode::by_test || (mode == HoldoutMode::automatic && measured.size() >= 2);
  if (by_test) {
    description = fmt::format("leave one test out ({} folds): fit the other tests, predict the one held out",
                              measured.size());
    for (std::size_t t = 0; t < measured.size(); ++t)
      folds.push_back({[t](const ResidualEntry& r) { return r.test != t; },
                       [t](const ResidualEntry& r) { return r.test == t; }});
  } else {
    description = "fit the loading branch (and loading observables), predict the unloading branch";
    folds.push_back({[](const ResidualEntry& r) { return !r.unloading; },
                     [](const ResidualEntry& r) { return r.unloading; }});
  }
  return folds;
}

// Held-out RMS pooled over folds. Each fold refits from `fold_starts[i]` (the fold's baseline
// optimum; effect parameters start absent), so nothing of the held-out data enters the fit
// but the starting point of the baseline fold fits (the full-data baseline optimum).
double heldout_gap(const DiagnosisModel& model, const TestSet& measured, const std::vector<std::string>& effects,
                   const std::vector<Fold>& folds, const std::vector<ParamValues>& fold_starts,
                   const DiagnosisSettings& settings, std::vector<ParamValues>* fold_optima = nullptr) {
  double ss = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < folds.size(); ++i) {
    const FitResult fit = fit_model(model, measured, effects, fold_starts[i], folds[i].fit, settings);
    if (fold_optima) fold_optima->push_back(fit.values);
    ss += weighted_sum_of_squares(fit.residuals, folds[i].predict);
    n += count(fit.residuals, folds[i].predict);
  }
  return n ? std::sqrt(ss / static_cast<double>(n)) : std::numeric_limits<double>::quiet_NaN();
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

// Where a feature lies in the test, for the plain-language verdict.
const char* region_of(const std::string& feature) {
  if (feature == segment::seating) return "the seating/preload segment";
  if (feature == segment::early_loading || feature == segment::late_loading || feature == observable::peak_strain)
    return "the virgin loading branch";
  if (feature == segment::first_unloading || feature == segment::unloading_tail || observable_is_unloading(feature))
    return "the unloading branch";
  if (feature == observable::bulk_density) return "the fill (bulk density)";
  return "the wall/base force balance";
}

// The region carrying most of the flagged misfit measured against the noise, sum (r/band)^2,
// curve points and observables together, and the observables furthest outside the band.
std::string describe_where(const WhereAnalysis& w) {
  std::map<std::string, double> region_z2;
  double total_z2 = 0;
  std::vector<const FeatureStats*> observables;
  for (const auto& f : w.pooled) {
    const double z2 = static_cast<double>(f.n) * f.z_rms * f.z_rms;
    total_z2 += z2;
    if (!f.flagged()) continue;
    region_z2[region_of(f.feature)] += z2;
    if (!f.is_curve) observables.push_back(&f);
  }
  if (region_z2.empty()) return "";
  std::sort(observables.begin(), observables.end(),
            [](const FeatureStats* a, const FeatureStats* b) { return std::abs(a->z_mean) > std::abs(b->z_mean); });
  const auto top = std::max_element(region_z2.begin(), region_z2.end(),
                                    [](const auto& a, const auto& b) { return a.second < b.second; });
  std::string text = fmt::format("the gap lies mainly in {} ({:.0f} % of the misfit measured against the packing noise)",
                                 top->first, total_z2 > 0 ? 100 * top->second / total_z2 : 0.0);
  for (std::size_t i = 0; i < std::min<std::size_t>(3, observables.size()); ++i)
    text += fmt::format("{}{} {:+.1f} bands", i ? ", " : "; furthest off: ", observables[i]->feature,
                        observables[i]->z_mean);
  return text;
}

// The kept residuals at `values`, weighted: the vector whose sum of squares is the objective.
std::vector<double> weighted_residuals(const DiagnosisModel& model, const TestSet& measured,
                                       const std::vector<std::string>& effects, const ParamValues& values,
                                       const Keep& keep, const SegmentSettings& segments) {
  std::vector<double> out;
  for (const auto& e : residuals_at(model, measured, effects, values, segments))
    if (keep(e)) out.push_back(std::sqrt(e.weight) * e.value);
  return out;
}

// See DiagnosisSettings::scan_steps_baseline. grid[0] is the start; the baseline parameters
// are the first `baseline_count` coordinates. Returns the predictions it added.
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
  // value (the baseline optimum) stays the fallback. Started from the absent value whenever it
  // scored best, the LIGGGHTS wall-friction refit returned there with 0 % every time: on a
  // chaotic objective the optimum a baseline fit selected scores better than any nearby
  // point of a steep effect (ratio 0.71 scored 0.24 and after one Gauss-Newton step 0.084,
  // against the baseline's 0.030), and a difference step from it sees noise.
  std::optional<std::pair<std::vector<double>, double>> absent_point;
  if (settings.packing_effect_scan_points > 0)
    for (const auto& name : effects) {
      const Effect& effect = find_effect(name);
      if (!(effect.changes_packing || settings.scan_every_effect) || effect.parameters.empty() ||
          start.count(effect.parameters.front().name))
        continue;
      const auto p = static_cast<std::size_t>(
          std::find_if(result.free_parameters.begin(), result.free_parameters.end(),
                       [&](const ParamSpec& spec) { return spec.name == effect.parameters.front().name; }) -
          result.free_parameters.begin());
      if (p == result.free_parameters.size()) continue;
      const int n = settings.packing_effect_scan_points;
      // The start itself (the absent value: the baseline optimum) is kept as the fallback, so
      // that a refit never ends above the baseline (the null case's shape refit did, by 146 %).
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
      if (settings.scan_steps_baseline)
        scan_evaluations += add_baseline_step_points(model, measured, effects, result.free_parameters,
                                                     model.baseline_parameters().size(), keep, settings, grid, batch);
      double best = std::numeric_limits<double>::infinity();
      const std::vector<double> absent_unit = grid[0];
      for (std::size_t g = 0; g < grid.size(); ++g) {
        const auto r = residuals_at(model, measured, effects, batch[g], settings.segments);
        const double f = weighted_sum_of_squares(r, keep);
        if (settings.progress) {
          std::string at;
          for (const auto& spec : result.free_parameters) at += fmt::format(" {}={:.4g}", spec.name, batch[g].at(spec.name));
          // What the objective is made of: its three largest features.
          std::map<std::string, double> by_feature;
          for (const auto& e : r)
            if (keep(e)) by_feature[e.feature] += e.weight * e.value * e.value;
          std::vector<std::pair<double, std::string>> parts;
          for (const auto& [feature, part] : by_feature) parts.emplace_back(part, feature);
          std::sort(parts.rbegin(), parts.rend());
          std::string largest;
          for (std::size_t i = 0; i < std::min<std::size_t>(3, parts.size()); ++i)
            largest += fmt::format("{}{} {:.3g}", i ? ", " : "", parts[i].second, parts[i].first);
          settings.progress(fmt::format("diagnosis: {} scan point {} of {}:{} objective {:.4g} ({})", name, g + 1,
                                        grid.size(), at, f, largest));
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
  OptimizationResult opt;
  if (settings.optimizer.algorithm == "lm") {
    // Least squares on sqrt(weight) * residual: its sum of squares is the scalar objective
    // below, and LM's large batched difference steps average DEM noise (least_squares.hpp).
    const BatchResiduals residuals = [&](const std::vector<std::vector<double>>& points) {
      std::vector<ParamValues> batch;
      for (const auto& u : points) batch.push_back(values_at(result.free_parameters, u));
      prefetch_with_effects(model, batch, effects);  // a DEM model runs the batch in parallel
      std::vector<std::vector<double>> out;
      for (const auto& u : points)
        out.push_back(weighted_residuals(model, measured, effects, values_at(result.free_parameters, u), keep,
                                         settings.segments));
      return out;
    };
    LeastSquaresSettings ls;
    ls.max_evaluations = settings.optimizer.max_evaluations;
    // No regression polish: its point may score above the start, and a candidate refit starts
    // at the baseline optimum, so keeping the best run keeps every candidate at or below it.
    ls.polish = false;
    opt = minimize_least_squares(residuals, start_unit, ls);
  } else {
    const auto objective = [&](const std::vector<double>& u) {
      const auto r = residuals_at(model, measured, effects, values_at(result.free_parameters, u), settings.segments);
      return weighted_sum_of_squares(r, keep);
    };
    opt = minimize(objective, start_unit, settings.optimizer);
  }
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

std::string signature_mismatch(const Effect& effect, const WhereAnalysis& where) {
  std::vector<std::string> flagged, wrong_way;
  for (const auto& f : where.pooled) {
    if (!f.flagged()) continue;
    flagged.push_back(f.feature);
    // residual = sim - meas < 0: the model is too low there, the effect must raise it.
    const Direction needed = f.mean < 0 ? Direction::raises : Direction::lowers;
    if (effect.can_move(f.feature, needed)) return "";
    if (effect.moves(f.feature)) wrong_way.push_back(f.feature);
  }
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  if (!wrong_way.empty()) return "moves " + join(wrong_way) + " only in the direction opposite to the residual";
  return "its signature touches none of the flagged features (" + join(flagged) + ")";
}

std::string unexplained_gap_verdict(const std::string& where_text, const std::vector<Candidate>& candidates) {
  // Named: the supported candidate that comes closest to explaining (the most excess closed),
  // not the AICc leader (on the example compliance, 33 %, ranked above wall friction, 49 %).
  const Candidate* closest = nullptr;
  for (const auto& c : candidates)
    if (c.supported && (!closest || c.excess_reduction > closest->excess_reduction)) closest = &c;
  return fmt::format("{}; no candidate effect explains it", where_text.empty() ? "there is a structured gap" : where_text) +
         (closest ? fmt::format(" (the closest, {}, closes only {:.0f} % of the gap beyond packing noise)", closest->label,
                                100 * closest->excess_reduction)
                  : " (none lowers AICc without raising the held-out error or losing the packing lottery)");
}

DiagnosisResult diagnose(const DiagnosisModel& model, const TestSet& measured, const ParamValues& baseline_start,
                         const DiagnosisSettings& settings) {
  DiagnosisResult d;
  d.model_name = model.name();
  d.segments = settings.segments;
  const auto started = std::chrono::steady_clock::now();
  const auto say = [&](const std::string& line) {
    if (settings.progress) settings.progress("diagnosis: " + line);
  };
  if (settings.refit_baseline) {
    DiagnosisSettings baseline_settings = settings;
    if (settings.baseline_max_evaluations > 0) baseline_settings.optimizer.max_evaluations = settings.baseline_max_evaluations;
    d.baseline = fit_model(model, measured, {}, baseline_start, kAll, baseline_settings);
  } else {
    d.baseline.free_parameters = model.baseline_parameters();
    d.baseline.values = baseline_start;
    for (const auto& spec : d.baseline.free_parameters) d.baseline.unit_x.push_back(to_unit(spec, baseline_start.at(spec.name)));
    d.baseline.residuals = residuals_at(model, measured, {}, baseline_start, settings.segments);
    d.baseline.objective = weighted_sum_of_squares(d.baseline.residuals, kAll);
  }
  d.baseline_fit_objective = d.baseline.objective;
  const auto locate_baseline_gap = [&] {
    d.before = locate_gap(d.baseline.residuals, settings.segments);
    d.gap_before = rms_gap(d.baseline.residuals, kAll);
    d.where_text = describe_where(d.before);
  };
  locate_baseline_gap();
  say(fmt::format("baseline objective {:.4g} after {} predictions; {}", d.baseline.objective, d.baseline.evaluations,
                  d.null_verdict() ? "no flagged feature" : d.where_text));
  const char* const null_text =
      "no structured gap beyond packing noise: no segment or observable exceeds the seed-scatter band "
      "and no runs test is significant";
  if (d.null_verdict() && !settings.fit_candidates_without_gap) {
    d.verdict = null_text;
    return d;
  }

  // Which: every registered effect the model supports, unless its signature rules it out.
  double excess_before = excess_gap(d.baseline.residuals);
  const auto score = [&](Candidate& c) {
    c.gap_after = rms_gap(c.fit.residuals, kAll);
    c.reduction = reduction(d.gap_before, c.gap_after);
    c.excess_reduction = reduction(excess_before, excess_gap(c.fit.residuals));
  };
  std::size_t fits_done = 0, fits_planned = 0;
  double best_objective = d.baseline.objective;
  std::string best_label = "baseline";
  const auto finish_fit = [&](Candidate& c) {
    c.fitted = true;
    c.k = c.fit.free_parameters.size();
    score(c);
    c.feature_z_rms.clear();
    for (const auto& f : locate_gap(c.fit.residuals, settings.segments).pooled) c.feature_z_rms[f.feature] = f.z_rms;
    ++fits_done;
    if (c.fit.objective < best_objective) {
      best_objective = c.fit.objective;
      best_label = c.label;
    }
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    const std::size_t left = fits_planned > fits_done ? fits_planned - fits_done : 0;
    say(fmt::format("fit {} of ~{}: {} objective {:.4g} (gap {:+.0f} %); best so far {} {:.4g}; ~{:.0f} min left",
                    fits_done, std::max(fits_planned, fits_done), c.label, c.fit.objective, -100 * c.reduction,
                    best_label, best_objective, elapsed / static_cast<double>(fits_done + 1) * static_cast<double>(left) / 60));
  };
  auto fit_candidate = [&](Candidate& c, const ParamValues& start) {
    c.fit = fit_model(model, measured, c.effects, start, kAll, settings);
    finish_fit(c);
  };
  std::vector<Candidate> fitted, skipped;
  for (const Effect& effect : effect_registry())
    if (supports(model, effect)) ++fits_planned;
  fits_planned += settings.pair_pool * (settings.pair_pool - 1) / 2;
  for (const Effect& effect : effect_registry()) {
    Candidate c;
    c.label = effect.name;
    c.effects = {effect.name};
    if (!supports(model, effect)) c.skip_reason = "the model does not implement it";
    else if (settings.prune_by_signature) c.skip_reason = signature_mismatch(effect, d.before);
    if (!c.skip_reason.empty()) {
      skipped.push_back(std::move(c));
      continue;
    }
    fit_candidate(c, d.baseline.values);
    fitted.push_back(std::move(c));
  }
  if (settings.project_candidates_on_baseline && settings.refit_baseline && !fitted.empty()) {
    std::vector<ParamValues> projections;
    for (const auto& c : fitted) {
      ParamValues v;
      for (const auto& spec : d.baseline.free_parameters) v[spec.name] = c.fit.values.at(spec.name);
      projections.push_back(std::move(v));
    }
    prefetch_with_effects(model, projections, {});
    for (std::size_t i = 0; i < fitted.size(); ++i) {
      auto r = residuals_at(model, measured, {}, projections[i], settings.segments);
      const double f = weighted_sum_of_squares(r, kAll);
      if (!(f < d.baseline.objective)) continue;
      d.baseline.values = projections[i];
      d.baseline.unit_x.clear();
      for (const auto& spec : d.baseline.free_parameters) d.baseline.unit_x.push_back(to_unit(spec, projections[i].at(spec.name)));
      d.baseline.residuals = std::move(r);
      d.baseline.objective = f;
      d.baseline.evaluations += 1;
      d.baseline_projected_from = fitted[i].label;
    }
    if (!d.baseline_projected_from.empty())
      say(fmt::format("baseline moved to the {} refit's baseline parameters (objective {:.4g}); candidates that did "
                      "not beat it are refitted from there",
                      d.baseline_projected_from, d.baseline.objective));
    if (!d.baseline_projected_from.empty()) {
      locate_baseline_gap();
      excess_before = excess_gap(d.baseline.residuals);
      for (auto& c : fitted) score(c);
      if (d.null_verdict() && !settings.fit_candidates_without_gap) {
        d.candidates = std::move(fitted);
        d.verdict = fmt::format("{} (at the baseline parameters of the {} refit, which beat the baseline fit)", null_text,
                                d.baseline_projected_from);
        return d;
      }
      if (settings.refit_from_projected_baseline) {
        for (const auto& c : fitted) fits_planned += c.fit.objective < d.baseline.objective ? 0 : 1;
        for (auto& c : fitted)
          if (!(c.fit.objective < d.baseline.objective)) fit_candidate(c, d.baseline.values);
      }
    }
  }
  const auto by_objective = [](const Candidate& a, const Candidate& b) { return a.fit.objective < b.fit.objective; };
  std::sort(fitted.begin(), fitted.end(), by_objective);
  if (settings.leader_polish_count > 0 && settings.leader_polish_evaluations > 0) {
    DiagnosisSettings polish = settings;
    polish.optimizer.max_evaluations = settings.leader_polish_evaluations;
    const std::size_t leaders = std::min(settings.leader_polish_count, fitted.size());
    fits_planned += leaders;
    for (std::size_t i = 0; i < leaders; ++i) {
      Candidate& c = fitted[i];
      if (!(c.fit.objective < d.baseline.objective)) continue;
      // The effect's parameters are in the start: no scan, LM from the optimum, which it
      // evaluates first, so the second descent never ends above the first.
      FitResult more = fit_model(model, measured, c.effects, c.fit.values, kAll, polish);
      const int spent = c.fit.evaluations + more.evaluations;
      if (more.objective < c.fit.objective) c.fit = std::move(more);
      c.fit.evaluations = spent;
      finish_fit(c);
    }
    std::sort(fitted.begin(), fitted.end(), by_objective);
  }
  if (!fitted.empty() && fitted.front().excess_reduction < settings.pair_threshold) {
    const std::size_t pool = std::min(settings.pair_pool, fitted.size());
    for (std::size_t i = 0; i < pool; ++i)
      for (std::size_t j = i + 1; j < pool; ++j) {
        Candidate c;
        c.label = fitted[i].label + " + " + fitted[j].label;
        c.effects = {fitted[i].label, fitted[j].label};
        // From the better single's optimum (fitted is sorted: i's), the other effect absent:
        // from the baseline the LIGGGHTS pair ended above its own first effect alone.
        fit_candidate(c, fitted[i].fit.values);
        fitted.push_back(std::move(c));
      }
  }

  // Information criteria on one effective sample size for all models: the lag-1
  // autocorrelation of the best-fitting model's residuals, the closest to the noise
  // (an under-fitted model's autocorrelation measures its misfit, not the noise).
  const FitResult& closest = fitted.empty() ? d.baseline
                                            : std::min_element(fitted.begin(), fitted.end(), by_objective)->fit;
  std::vector<double> sequence;
  std::vector<std::size_t> block_starts;
  for (std::size_t i = 0; i < closest.residuals.size(); ++i) {
    const auto& r = closest.residuals[i];
    if (i > 0 && (r.test != closest.residuals[i - 1].test || r.unloading != closest.residuals[i - 1].unloading ||
                  !r.is_curve))
      block_starts.push_back(i);
    sequence.push_back(std::sqrt(r.weight) * r.value);
  }
  d.n = static_cast<double>(sequence.size());
  d.rho1 = std::clamp(lag1_autocorrelation(sequence, block_starts), 0.0, 0.99);  // negative: keep n
  d.n_eff = effective_sample_size(d.n, d.rho1);
  const std::size_t k0 = d.baseline.free_parameters.size();
  d.baseline_aicc = aicc(d.baseline.objective, d.n_eff, k0);
  d.baseline_bic = bic(d.baseline.objective, d.n_eff, k0);

  for (auto& c : fitted) {
    c.aicc = aicc(c.fit.objective, d.n_eff, c.k);
    c.bic = bic(c.fit.objective, d.n_eff, c.k);
    c.delta_aicc = c.aicc - d.baseline_aicc;
    c.delta_bic = c.bic - d.baseline_bic;
    c.refills = std::any_of(c.effects.begin(), c.effects.end(), [&](const std::string& e) { return model.refills(e); });
    c.supported = c.delta_aicc < -settings.min_aicc_improvement;
    // The packing lottery, drawn only where it decides: the baseline model at this
    // candidate's baseline parameters (its effect dropped) on the lottery's beds.
    if (c.refills && c.supported && settings.packing_lottery) {
      ParamValues at;
      for (const auto& spec : d.baseline.free_parameters) at[spec.name] = c.fit.values.at(spec.name);
      std::vector<double> lottery;
      for (const TestSet& bed : model.packing_lottery(at)) {
        lottery.push_back(weighted_sum_of_squares(compute_residuals(bed, measured, settings.segments), kAll));
        if (!(lottery.back() >= c.lottery_best)) c.lottery_best = lottery.back();
      }
      c.lottery_beds = lottery.size();
      c.lottery_p = lottery_p_value(lottery, c.fit.objective, c.fit.evaluations);
      // NaN (no lottery, or too few beds for a p-value): the best bed alone decides.
      c.beats_lottery = !(c.fit.objective >= c.lottery_best) && !(c.lottery_p >= settings.lottery_alpha);
      c.supported = c.beats_lottery;
      if (c.lottery_beds > 0)
        say(fmt::format("packing lottery: {} {:.4g} against a new fill alone, at its baseline parameters, {:.4g} (best of "
                        "{}); p = {:.2g} that the best of {} new fills does as well",
                        c.label, c.fit.objective, c.lottery_best, c.lottery_beds, c.lottery_p, c.fit.evaluations));
    }
    c.heldout_after = c.heldout_reduction = std::numeric_limits<double>::quiet_NaN();
  }
  std::stable_sort(fitted.begin(), fitted.end(), [](const Candidate& a, const Candidate& b) { return a.aicc < b.aicc; });

  // Held-out error: the baseline's fold optima are the starts of every candidate's folds. A
  // candidate that raises the held-out error is not supported (NaN: no hold-out).
  const std::vector<Fold> folds = holdout_folds(measured, settings.holdout, d.holdout_description);
  const bool limited = settings.holdout_leaders > 0;
  std::vector<ParamValues> fold_baselines;
  d.heldout_before = std::numeric_limits<double>::quiet_NaN();
  const auto fit_baseline_folds = [&] {
    if (folds.empty() || !fold_baselines.empty()) return;
    say("held-out: refitting the baseline on the fitting folds");
    d.heldout_before = heldout_gap(model, measured, {}, folds, std::vector<ParamValues>(folds.size(), d.baseline.values),
                                   settings, &fold_baselines);
  };
  if (!limited) fit_baseline_folds();
  std::size_t heldout_fitted = 0;
  for (auto& c : fitted) {
    if (folds.empty()) break;
    if (limited && (heldout_fitted == settings.holdout_leaders ||
                    !(c.supported && c.excess_reduction >= settings.explain_threshold)))
      continue;
    fit_baseline_folds();
    c.heldout_after = heldout_gap(model, measured, c.effects, folds, fold_baselines, settings);
    c.heldout_reduction = reduction(d.heldout_before, c.heldout_after);
    if (settings.holdout_vetoes) c.supported = c.supported && !(c.heldout_after > d.heldout_before);
    ++heldout_fitted;
    say(fmt::format("held-out: {} {:.4g} against the baseline's {:.4g} ({:+.0f} %)", c.label, c.heldout_after,
                    d.heldout_before, -100 * c.heldout_reduction));
    if (limited && c.supported) break;  // the leader holds on the data it never saw
  }
  if (limited && !folds.empty())
    d.holdout_description += fmt::format("; held-out fits for at most {} candidate(s) that explain the gap on the "
                                         "fitting data, in AICc order",
                                         settings.holdout_leaders);
  for (auto& c : fitted) c.explains = c.supported && c.excess_reduction >= settings.explain_threshold;
  d.candidates = std::move(fitted);
  for (std::size_t i = 0; i < d.candidates.size(); ++i)
    if (!d.best && d.candidates[i].explains) d.best = i;
  d.candidates.insert(d.candidates.end(), skipped.begin(), skipped.end());

  if (!d.best) {
    d.verdict = unexplained_gap_verdict(d.where_text, d.candidates);
    return d;
  }
  Candidate& best = d.candidates[*d.best];
  d.after = locate_gap(best.fit.residuals, settings.segments);
  for (auto& p : parameter_uncertainty(model, measured, best.fit, d.n_eff, settings))
    if (!d.baseline.values.count(p.name)) best.extra_parameters.push_back(p);
  const bool single = best.effects.size() == 1;
  const std::string which = single ? best.label + " explains it"
                                                     : best.effects[0] + " together with " + best.effects[1] + " explain it";
  d.verdict = fmt::format("{}; {}; adding {} shrinks the total gap by {:.0f} %",
                          d.where_text.empty() ? "there is a structured gap" : d.where_text, which, single ? "it" : "them",
                          100 * best.reduction);
  if (std::isfinite(best.heldout_reduction))
    d.verdict += best.heldout_reduction >= 0
                     ? fmt::format(" and the held-out gap by {:.0f} %", 100 * best.heldout_reduction)
                     : fmt::format(", but the held-out gap grows by {:.0f} % (fitted without the held-out data it "
                                   "predicts them worse than the baseline)",
                                   -100 * best.heldout_reduction);
  return d;
}

}  // namespace graincal::diagnosis
