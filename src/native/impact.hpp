#pragma once
// The native kernel's run of a single-contact case (core/impact_case.hpp).
#include "core/impact_case.hpp"

namespace graincal::native {

ImpactResult simulate_impact(const ImpactCase& c);

}  // namespace graincal::native
