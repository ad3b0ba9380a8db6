#pragma once
// The scenarios the diagnosis writes decks for: a base scenario with each registered effect
// that changes the simulation applied at its example value (and at a second, stronger one),
// labelled "<effect>=<value>". Exact effects (curve transforms) write no deck of their own.
#include <string>
#include <vector>

#include <fmt/format.h>

#include "diagnosis/effects/registry.hpp"
#include "study/engine_diagnosis_model.hpp"
#include "core/scenario.hpp"

namespace graincal::test_support {

struct DeckVariant {
  std::string label;
  Scenario scenario;
  std::string error;  // why the effect cannot be applied to this scenario (then no decks)
};

inline std::vector<DeckVariant> effect_deck_variants(const Scenario& base) {
  std::vector<DeckVariant> out;
  for (const diagnosis::Effect& effect : diagnosis::effect_registry()) {
    if (effect.exact()) continue;
    const auto& p = effect.parameters.front();
    for (double value : {p.example, p.absent + 1.5 * (p.example - p.absent)}) {
      Scenario s = base;
      std::string error;
      try {
        diagnosis::apply_effects(s, {{p.name, value}}, {effect.name});
      } catch (const std::exception& e) {
        error = e.what();
      }
      out.push_back({fmt::format("{}={:.6g}", effect.name, value), std::move(s), std::move(error)});
    }
  }
  return out;
}

}  // namespace graincal::test_support
