#include "analysis/effects/registry.hpp"

#include <algorithm>

#include "core/error.hpp"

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

const std::vector<Effect>& effect_registry() {
  static const std::vector<Effect> effects{
      contact_plasticity_effect(), wall_friction_effect(),      particle_shape_effect(),
      polydispersity_effect(),     machine_compliance_effect(), packing_density_effect(),
  };
  return effects;
}

const Effect& find_effect(const std::string& name) {
  for (const auto& e : effect_registry())
    if (e.name == name) return e;
  throw ConfigError("unknown effect '" + name + "'");
}

}  // namespace graincal::diagnosis
