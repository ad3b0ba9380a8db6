#pragma once
// What a Scenario may ask of an engine beyond spheres with Hertz-Mindlin contacts and the
// oedometer walls; Engine::supports answers for each (core/engine.hpp).
#include <string>

namespace graincal {

enum class EngineCapability {
  plastic_contacts,    // an elasto-plastic normal law (Scenario::contact_plasticity_ratio)
  multisphere_clumps,  // rigid 3-sphere bodies (SizeDistribution::clump_aspect_ratio > 1)
  cohesion,            // a cohesive contact law (Scenario::cohesion_energy_density_j_m3)
};

std::string to_string(EngineCapability capability);

}  // namespace graincal
