// Stage 5: pairs among the best singles, when no single closes enough of the excess gap.
#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {

void fit_pairs(DiagnosisState& state) {
  auto& fitted = state.fitted;
  const PairStageSettings& pairs = state.settings.pairs;
  if (fitted.empty() || !(fitted.front().excess_reduction < pairs.threshold)) return;
  const std::size_t pool = std::min(pairs.pool, fitted.size());
  for (std::size_t i = 0; i < pool; ++i)
    for (std::size_t j = i + 1; j < pool; ++j) {
      Candidate c;
      c.label = fitted[i].label + " + " + fitted[j].label;
      c.effects = {fitted[i].label, fitted[j].label};
      // From the better single's optimum (fitted is sorted by objective), the other effect absent.
      state.fit_candidate(c, fitted[i].fit.values);
      fitted.push_back(std::move(c));
    }
}

}  // namespace graincal::diagnosis
