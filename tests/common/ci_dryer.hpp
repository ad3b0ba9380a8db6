#pragma once
// A CI-scale dryer channel (core/dryer.hpp): wheat in a channel 30 mm wide with one baffle of
// 12 mm every 45 mm, an 8 mm slab, 0.25 s of pour, 0.1 s of warm-up and 0.3 s measured.
#include <filesystem>

#include "core/dryer.hpp"
#include "io/config.hpp"

namespace graincal::test_scenarios {

inline DryerTest ci_dryer(double grain_wall_friction, double particle_friction) {
  DryerTest t;
  t.material = load_material_file(std::filesystem::path(GRAINCAL_SOURCE_DIR) / "data/materials/wheat.toml");
  t.channel.width_m = 0.03;
  t.channel.depth_m = 0.008;
  t.channel.baffle_count = 1;
  t.channel.baffle_spacing_m = 0.045;
  t.channel.baffle_length_m = 0.012;
  t.flow.settle_s = 0.25;
  t.flow.warm_up_s = 0.1;
  t.flow.measure_s = 0.3;
  t.flow.dead_zone_interval_s = 0.1;
  t.grain_wall_friction = grain_wall_friction;
  t.particle_friction = particle_friction;
  t.packing_seed = 3;
  return t;
}

}  // namespace graincal::test_scenarios
