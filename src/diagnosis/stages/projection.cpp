// Stage 3: the baseline model at each candidate's baseline parameters (its effect dropped).
// One that scores below the baseline fit becomes the baseline: a short DEM baseline fit can
// stop above its optimum and would credit every candidate with its own unfinished descent.
#include <fmt/format.h>

#include "diagnosis/observer.hpp"
#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {

void project_candidates_on_baseline(DiagnosisState& state) {
  const DiagnosisSettings& settings = state.settings;
  DiagnosisResult& d = state.result;
  if (!(settings.projection.project && settings.baseline.refit && !state.fitted.empty())) return;
  std::vector<ParamValues> projections;
  for (const auto& c : state.fitted) {
    ParamValues v;
    for (const auto& spec : d.baseline.free_parameters) v[spec.name] = c.fit.values.at(spec.name);
    projections.push_back(std::move(v));
  }
  prefetch_with_effects(state.model, projections, {});
  for (std::size_t i = 0; i < state.fitted.size(); ++i) {
    auto r = residuals_at(state.model, state.measured, {}, projections[i], settings.segments);
    const double f = weighted_sum_of_squares(r, kAllResiduals);
    if (!(f < d.baseline.objective)) continue;
    d.baseline.values = projections[i];
    d.baseline.unit_x.clear();
    for (const auto& spec : d.baseline.free_parameters) d.baseline.unit_x.push_back(to_unit(spec, projections[i].at(spec.name)));
    d.baseline.residuals = std::move(r);
    d.baseline.objective = f;
    d.baseline.evaluations += 1;
    d.baseline_projected_from = state.fitted[i].label;
  }
  if (d.baseline_projected_from.empty()) return;
  if (settings.observer) settings.observer->baseline_projected(d);
  state.locate_baseline_gap();
  state.excess_before = excess_gap(d.baseline.residuals);
  for (auto& c : state.fitted) state.score(c);
  if (d.null_verdict() && !settings.candidates.fit_without_gap) {
    d.candidates = std::move(state.fitted);
    d.verdict = fmt::format("{} (at the baseline parameters of the {} refit, which beat the baseline fit)", kNullVerdict,
                            d.baseline_projected_from);
    state.finished = true;
    return;
  }
  if (!settings.projection.refit_from_projected) return;
  for (const auto& c : state.fitted) state.fits_planned += c.fit.objective < d.baseline.objective ? 0 : 1;
  for (auto& c : state.fitted)
    if (!(c.fit.objective < d.baseline.objective)) state.fit_candidate(c, d.baseline.values);
}

}  // namespace graincal::diagnosis
