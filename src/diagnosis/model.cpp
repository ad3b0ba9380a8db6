#include "diagnosis/model.hpp"

#include "diagnosis/effects/registry.hpp"
#include "core/error.hpp"

namespace graincal::diagnosis {

bool supports(const DiagnosisModel& model, const Effect& effect) { return effect.exact() || model.implements(effect.name); }

bool DiagnosisModel::refills(const std::string& effect_name) const { return find_effect(effect_name).changes_packing; }

TestSet DiagnosisModel::predict_variant(const TestVariant& variant, const ParamValues& /*values*/,
                                        const std::vector<std::string>& /*active_effects*/) const {
  throw ConfigError("model '" + name() + "' cannot predict the variant test '" + variant.name + "'");
}

namespace {

// Splits effects into the model's and the exact transforms; an effect that is neither is an error.
std::vector<std::string> model_effects(const DiagnosisModel& model, const std::vector<std::string>& effect_names,
                                       std::vector<const Effect*>* exact) {
  std::vector<std::string> engine_effects;
  for (const auto& name : effect_names) {
    const Effect& effect = find_effect(name);
    if (effect.exact()) {
      if (exact) exact->push_back(&effect);
    } else if (model.implements(name)) {
      engine_effects.push_back(name);
    } else {
      throw ConfigError("model '" + model.name() + "' does not implement effect '" + name + "'");
    }
  }
  return engine_effects;
}

}  // namespace

void prefetch_with_effects(const DiagnosisModel& model, const std::vector<ParamValues>& values,
                           const std::vector<std::string>& effect_names) {
  model.prefetch(values, model_effects(model, effect_names, nullptr));
}

namespace {

// `predict` (the model's own prediction for its effects), then the exact effects' transforms.
template <class Predict>
TestSet with_exact_effects(const DiagnosisModel& model, const ParamValues& values,
                           const std::vector<std::string>& effect_names, const Predict& predict) {
  std::vector<const Effect*> exact;
  TestSet tests = predict(model_effects(model, effect_names, &exact));
  for (const Effect* effect : exact)
    for (auto& test : tests) effect->transform(test, values);
  return tests;
}

}  // namespace

TestSet predict_with_effects(const DiagnosisModel& model, const ParamValues& values,
                             const std::vector<std::string>& effect_names) {
  return with_exact_effects(model, values, effect_names,
                            [&](const std::vector<std::string>& own) { return model.predict(values, own); });
}

TestSet predict_variant_with_effects(const DiagnosisModel& model, const TestVariant& variant, const ParamValues& values,
                                     const std::vector<std::string>& effect_names) {
  return with_exact_effects(model, values, effect_names, [&](const std::vector<std::string>& own) {
    return model.predict_variant(variant, values, own);
  });
}

}  // namespace graincal::diagnosis
