// Stage 8: held-out error. The baseline's fold optima are the starts of every candidate's
// folds; a candidate that raises the held-out error loses its support where the held-out
// fits decide (HoldoutStageSettings::vetoes).
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "diagnosis/observer.hpp"
#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {
namespace {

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
    n += count_residuals(fit.residuals, folds[i].predict);
  }
  return n ? std::sqrt(ss / static_cast<double>(n)) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

void check_holdout(DiagnosisState& state) {
  const DiagnosisSettings& settings = state.settings;
  DiagnosisResult& d = state.result;
  const std::vector<Fold> folds = holdout_folds(state.measured, settings.holdout.mode, d.holdout_description);
  const bool limited = settings.holdout.leaders > 0;
  std::vector<ParamValues> fold_baselines;
  d.heldout_before = std::numeric_limits<double>::quiet_NaN();
  const auto fit_baseline_folds = [&] {
    if (folds.empty() || !fold_baselines.empty()) return;
    if (settings.observer) settings.observer->holdout_baseline_started();
    d.heldout_before = heldout_gap(state.model, state.measured, {}, folds,
                                   std::vector<ParamValues>(folds.size(), d.baseline.values), settings, &fold_baselines);
  };
  if (!limited) fit_baseline_folds();
  std::size_t heldout_fitted = 0;
  for (auto& c : state.fitted) {
    if (folds.empty()) break;
    if (limited && (heldout_fitted == settings.holdout.leaders ||
                    !(c.supported && c.excess_reduction >= settings.support.explain_threshold)))
      continue;
    fit_baseline_folds();
    c.heldout_after = heldout_gap(state.model, state.measured, c.effects, folds, fold_baselines, settings);
    c.heldout_reduction = reduction(d.heldout_before, c.heldout_after);
    if (settings.holdout.vetoes) c.supported = c.supported && !(c.heldout_after > d.heldout_before);
    ++heldout_fitted;
    if (settings.observer) settings.observer->holdout_fitted(c, d.heldout_before);
    if (limited && c.supported) break;  // the leader holds on the data it never saw
  }
  if (limited && !folds.empty())
    d.holdout_description += fmt::format("; held-out fits for at most {} candidate(s) that explain the gap on the "
                                         "fitting data, in AICc order",
                                         settings.holdout.leaders);
}

}  // namespace graincal::diagnosis
