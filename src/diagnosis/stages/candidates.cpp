// Stage 2: every registered effect the model supports, unless its signature rules it out,
// refitted from the baseline optimum.
#include "diagnosis/effects/registry.hpp"
#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {

void fit_single_candidates(DiagnosisState& state) {
  const DiagnosisSettings& settings = state.settings;
  state.excess_before = excess_gap(state.result.baseline.residuals);
  for (const Effect& effect : effect_registry())
    if (supports(state.model, effect) && !settings.candidates.not_candidates.count(effect.name)) ++state.fits_planned;
  state.fits_planned += settings.pairs.pool * (settings.pairs.pool - 1) / 2;
  for (const Effect& effect : effect_registry()) {
    Candidate c;
    c.label = effect.name;
    c.effects = {effect.name};
    if (const auto excluded = settings.candidates.not_candidates.find(effect.name);
        excluded != settings.candidates.not_candidates.end())
      c.skip_reason = excluded->second;
    else if (!supports(state.model, effect)) c.skip_reason = "the model does not implement it";
    else if (settings.candidates.prune_by_signature) c.skip_reason = signature_mismatch(effect, state.result.before);
    if (!c.skip_reason.empty()) {
      state.skipped.push_back(std::move(c));
      continue;
    }
    state.fit_candidate(c, state.result.baseline.values);
    state.fitted.push_back(std::move(c));
  }
}

}  // namespace graincal::diagnosis
