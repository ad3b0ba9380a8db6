#include "core/contact_law.hpp"

#include <fmt/format.h>

#include "core/error.hpp"

namespace graincal {

ContactLaw compression_law(const Scenario& s) {
  if (s.contact_plasticity_ratio > 0 && s.cohesion_energy_density_j_m3 > 0)
    throw ConfigError("contact plasticity and cohesion together are not supported: edinburgh carries its own adhesion");
  if (s.cohesion_energy_density_j_m3 < 0)
    throw ConfigError(fmt::format("cohesion_energy_density_j_m3 {} must not be negative", s.cohesion_energy_density_j_m3));
  return {s.contact_plasticity_ratio, s.cohesion_energy_density_j_m3};
}

}  // namespace graincal
