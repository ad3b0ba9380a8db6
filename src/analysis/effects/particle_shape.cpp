// Non-spherical shape: grains as clumps of aspect ratio alpha (length / width); alpha = 1 is
// the sphere baseline. Interlocking stiffens the bed as it densifies and locks in strain.
#include "analysis/effects/registry.hpp"

namespace graincal::diagnosis {

Effect particle_shape_effect() {
  Effect e;
  e.name = "particle_shape";
  e.description = "non-spherical grains (clump aspect ratio): stiffer late loading, more residual strain";
  e.parameters = {{.name = "aspect_ratio", .unit = "1", .lower = 1.0, .upper = 2.5,
                   .log_scale = false, .absent = 1.0, .example = 1.6,
                   .description = "clump length / width"}};
  e.signature = {{segment::late_loading, Direction::lowers},
                 {observable::peak_strain, Direction::lowers},
                 {observable::residual_strain, Direction::raises},
                 {observable::unloading_modulus, Direction::raises}};
  e.changes_packing = true;
  return e;
}

}  // namespace graincal::diagnosis
