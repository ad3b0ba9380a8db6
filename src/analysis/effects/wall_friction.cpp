// Particle-wall friction distinct from particle-particle friction: mu_w = ratio * mu_s.
// The steel cylinder carries part of the piston load by friction (Janssen 1895), so the
// ratio sets the base/piston force ratio and the mean stress in the bed.
#include "analysis/effects/registry.hpp"

namespace graincal::diagnosis {

Effect wall_friction_effect() {
  Effect e;
  e.name = "wall_friction";
  e.description = "particle-wall friction differs from particle-particle friction";
  e.parameters = {{.name = "wall_friction_ratio", .unit = "1", .lower = 0.25, .upper = 4.0,
                   .log_scale = true, .absent = 1.0, .example = 0.45,
                   .description = "mu_wall / mu_s"}};
  // More wall friction: less load reaches the base, a stiffer-looking bed.
  e.signature = {{observable::base_piston_ratio, Direction::lowers},
                 {observable::lateral_stress_ratio, Direction::raises},
                 {segment::early_loading, Direction::lowers},
                 {segment::late_loading, Direction::lowers},
                 {observable::peak_strain, Direction::lowers}};
  return e;
}

}  // namespace graincal::diagnosis
