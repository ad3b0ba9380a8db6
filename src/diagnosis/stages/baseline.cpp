// Stage 1: the baseline, refitted on the diagnosis residuals or taken as given, and where
// its gap lies.
#include "diagnosis/observer.hpp"
#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {

const char* const kNullVerdict =
    "no structured gap beyond packing noise: no segment or observable exceeds the seed-scatter band "
    "and no runs test is significant";

void fit_baseline(DiagnosisState& state, const ParamValues& start) {
  DiagnosisResult& d = state.result;
  const DiagnosisSettings& settings = state.settings;
  if (settings.baseline.refit) {
    DiagnosisSettings baseline_settings = settings;
    if (settings.baseline.max_evaluations > 0) baseline_settings.optimizer.max_evaluations = settings.baseline.max_evaluations;
    d.baseline = fit_model(state.model, state.measured, {}, start, kAllResiduals, baseline_settings);
  } else {
    d.baseline.free_parameters = state.model.baseline_parameters();
    d.baseline.values = start;
    for (const auto& spec : d.baseline.free_parameters) d.baseline.unit_x.push_back(to_unit(spec, start.at(spec.name)));
    d.baseline.residuals = residuals_at(state.model, state.measured, {}, start, settings.segments);
    d.baseline.objective = weighted_sum_of_squares(d.baseline.residuals, kAllResiduals);
  }
  d.baseline_fit_objective = d.baseline.objective;
  state.best_objective = d.baseline.objective;
  state.locate_baseline_gap();
  if (settings.observer) settings.observer->baseline_fitted(d);
  if (d.null_verdict() && !settings.candidates.fit_without_gap) {
    d.verdict = kNullVerdict;
    state.finished = true;
  }
}

}  // namespace graincal::diagnosis
