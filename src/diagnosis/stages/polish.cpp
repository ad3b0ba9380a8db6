// Stage 4: a second descent for the leading candidates from their optimum: a short DEM
// budget stops on a curved valley, and the ranking and the gap reduction are read off them.
#include <algorithm>

#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {
namespace {
bool by_objective(const Candidate& a, const Candidate& b) { return a.fit.objective < b.fit.objective; }
}  // namespace

void polish_leaders(DiagnosisState& state) {
  const DiagnosisSettings& settings = state.settings;
  auto& fitted = state.fitted;
  std::sort(fitted.begin(), fitted.end(), by_objective);
  if (!(settings.polish.count > 0 && settings.polish.evaluations > 0)) return;
  DiagnosisSettings polish = settings;
  polish.optimizer.max_evaluations = settings.polish.evaluations;
  const std::size_t leaders = std::min(settings.polish.count, fitted.size());
  state.fits_planned += leaders;
  for (std::size_t i = 0; i < leaders; ++i) {
    Candidate& c = fitted[i];
    if (!(c.fit.objective < state.result.baseline.objective)) continue;
    // The effect's parameters are in the start: no scan, LM from the optimum, which it
    // evaluates first, so the second descent never ends above the first.
    FitResult more = fit_model(state.model, state.measured, c.effects, c.fit.values, kAllResiduals, polish);
    const int spent = c.fit.evaluations + more.evaluations;
    if (more.objective < c.fit.objective) c.fit = std::move(more);
    c.fit.evaluations = spent;
    state.finish_fit(c);
  }
  std::sort(fitted.begin(), fitted.end(), by_objective);
}

}  // namespace graincal::diagnosis
