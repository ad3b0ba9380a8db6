#include "analysis/diagnosis_model.hpp"

#include "analysis/effects/registry.hpp"
#include "core/error.hpp"

namespace graincal::diagnosis {

bool supports(const DiagnosisModel& model, const Effect& effect) {
  return static_cast<bool>(effect.exact_transform) || model.implements(effect.name);
}

TestSet predict_with_effects(const DiagnosisModel& model, const ParamValues& values,
                             const std::vector<std::string>& effect_names) {
  std::vector<std::string> engine_effects;
  std::vector<const Effect*> exact;
  for (const auto& name : effect_names) {
    const Effect& effect = find_effect(name);
    if (effect.exact_transform) exact.push_back(&effect);
    else if (model.implements(name)) engine_effects.push_back(name);
    else throw ConfigError("model '" + model.name() + "' does not implement effect '" + name + "'");
  }
  TestSet tests = model.predict(values, engine_effects);
  for (const Effect* effect : exact)
    for (auto& test : tests) effect->exact_transform(test, values);
  return tests;
}

}  // namespace graincal::diagnosis
