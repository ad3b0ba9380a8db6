#pragma once
// The sunflower-on-steel material set used by the native benchmark and tests: G = 11 MPa,
// nu = 0.4, rho = 759 kg/m3 (sunflower Table 1, see tests/unit/test_scenario.cpp) on a steel
// wall; the contact properties are illustrative, not calibrated.
#include "core/scenario.hpp"

namespace graincal::native {

inline MaterialSet sunflower_on_steel() {
  MaterialSet m;
  m.name = "sunflower-on-steel";
  m.particle = {"sunflower", 11e6, 0.4, 759};
  m.wall = {"steel", 79e9, 0.3, 7850};
  m.particle_particle = {0.5, 0.5, 0.05};
  m.particle_wall = {0.5, 0.3, 0.05};
  m.source = "G, nu, rho: sunflower Table 1; contact properties illustrative";
  return m;
}

}  // namespace graincal::native
