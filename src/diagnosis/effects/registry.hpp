#pragma once
// The effect registry: every effect of effects/list.hpp, built once, in a fixed order.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "diagnosis/effects/effect.hpp"
#include "diagnosis/effects/list.hpp"

namespace graincal::diagnosis {

#define GRAINCAL_DECLARE_EFFECT(effect) std::unique_ptr<Effect> make_##effect##_effect();
GRAINCAL_DIAGNOSIS_EFFECTS(GRAINCAL_DECLARE_EFFECT)
#undef GRAINCAL_DECLARE_EFFECT

// Every registered effect, in a fixed order.
const std::vector<std::reference_wrapper<const Effect>>& effect_registry();

// The registered effect of that name; throws ConfigError for an unknown name.
const Effect& find_effect(const std::string& name);

}  // namespace graincal::diagnosis
