#include "diagnosis/effects/registry.hpp"

#include <algorithm>

namespace graincal::diagnosis {

bool Effect::moves(const std::string& feature) const {
  return std::any_of(signature.begin(), signature.end(),
                     [&](const SignatureEntry& e) { return e.feature == feature; });
}

bool Effect::can_move(const std::string& feature, Direction needed) const {
  const bool two_sided = !parameters.empty() && parameters.front().two_sided();
  return std::any_of(signature.begin(), signature.end(), [&](const SignatureEntry& e) {
    return e.feature == feature && (two_sided || e.direction == needed);
  });
}

double Effect::value(const ParamValues& values, std::size_t index) const {
  const ParamSpec& spec = parameters.at(index);
  const auto it = values.find(spec.name);
  return it == values.end() ? spec.absent : it->second;
}

const std::vector<std::reference_wrapper<const Effect>>& effect_registry() {
  static const std::vector<std::unique_ptr<Effect>> owned = [] {
    std::vector<std::unique_ptr<Effect>> out;
#define GRAINCAL_MAKE_EFFECT(effect) out.push_back(make_##effect##_effect());
    GRAINCAL_DIAGNOSIS_EFFECTS(GRAINCAL_MAKE_EFFECT)
#undef GRAINCAL_MAKE_EFFECT
    return out;
  }();
  static const std::vector<std::reference_wrapper<const Effect>> effects = [] {
    std::vector<std::reference_wrapper<const Effect>> out;
    for (const auto& effect : owned) out.push_back(std::cref(*effect));
    return out;
  }();
  return effects;
}

const Effect& find_effect(const std::string& name) {
  for (const Effect& e : effect_registry())
    if (e.name == name) return e;
  throw ConfigError("unknown effect '" + name + "'");
}

}  // namespace graincal::diagnosis
