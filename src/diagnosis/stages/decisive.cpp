// Stage 10: when the two best models (by AICc, the baseline among them) explain the data
// equally, the extra test that would tell them apart (diagnosis/decisive.hpp).
#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {

void suggest_decisive_test(DiagnosisState& state) {
  const auto pair = equally_explaining(state.result, state.settings);
  if (pair) state.result.decisive = decisive_test(state.model, state.measured, pair->first, pair->second, state.settings);
}

}  // namespace graincal::diagnosis
