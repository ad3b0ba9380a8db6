#pragma once
// The one place where effects are registered. To add an effect: write
// effects/<name>.cpp defining `Effect <name>_effect()`, declare it below, list it in
// effect_registry() in registry.cpp.
#include <string>
#include <vector>

#include "analysis/effects/effect.hpp"

namespace graincal::diagnosis {

Effect contact_plasticity_effect();
Effect wall_friction_effect();
Effect particle_shape_effect();
Effect polydispersity_effect();
Effect machine_compliance_effect();
Effect packing_density_effect();

// Every registered effect, in a fixed order.
const std::vector<Effect>& effect_registry();

// The registered effect of that name; throws ConfigError for an unknown name.
const Effect& find_effect(const std::string& name);

}  // namespace graincal::diagnosis
