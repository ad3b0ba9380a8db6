#pragma once
// The contact law of a compression beyond elastic Hertz-Mindlin: EEPA plasticity
// (core/eepa.hpp) or SJKR cohesion, as both engines run it, validated once here.
#include "core/scenario.hpp"

namespace graincal {

struct ContactLaw {
  double plasticity_ratio = 0;              // > 0: EEPA (`edinburgh`)
  double cohesion_energy_density_j_m3 = 0;  // > 0: SJKR (`cohesion sjkr`)
};

// The scenario's compression law. Throws ConfigError for plasticity with cohesion (edinburgh
// carries its own adhesion) and for a negative cohesion energy density.
ContactLaw compression_law(const Scenario& s);

}  // namespace graincal
