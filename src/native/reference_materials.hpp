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

// The benchmark oedometer (bench/): 100 mm cylinder, fill height 60 mm (about 1000 spheres
// after levelling), r = 3.5, 4.0, 4.5 mm in equal mass fractions.
inline Scenario sunflower_benchmark_scenario(double target_force_n) {
  Scenario s;
  s.material = sunflower_on_steel();
  s.fill_material = s.material;
  s.sizes = {{0.0035, 0.004, 0.0045}, {1.0 / 3, 1.0 / 3, 1.0 / 3}};
  s.apparatus = {0.1, 0.08, 0.06};
  s.protocol.target_force_n = target_force_n;
  return s;
}

}  // namespace graincal::native
