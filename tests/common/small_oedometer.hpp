#pragma once
// A short native oedometer: a 40 mm cylinder with about 100 sunflower-like spheres, so that the
// whole protocol takes about a second.
#include "core/scenario.hpp"
#include "native/reference_materials.hpp"

namespace graincal::test_scenarios {

inline Scenario small_oedometer() {
  Scenario s;
  s.material = native::sunflower_on_steel();
  s.fill_material = s.material;
  s.sizes = {{0.003, 0.0035}, {0.5, 0.5}};
  s.apparatus = {0.04, 0.04, 0.025};
  s.protocol.preload_force_n = 5;
  s.protocol.target_force_n = 60;
  s.protocol.end_force_n = 2;
  s.numerics.fill.insertion_time_s = 0.2;
  s.numerics.fill.settle_time_s = 0.15;
  return s;
}

}  // namespace graincal::test_scenarios
