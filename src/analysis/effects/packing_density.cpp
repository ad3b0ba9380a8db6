// Initial packing density: a shift of the solid fraction of the bed before loading (the
// lab's filling is denser or looser than the simulated pour). It sets how much the bed
// seats under the first load, and the bulk density.
#include "analysis/effects/registry.hpp"

namespace graincal::diagnosis {

Effect packing_density_effect() {
  Effect e;
  e.name = "packing_density";
  e.description = "initial solid fraction differs from the simulated fill: seating shift";
  e.parameters = {{.name = "packing_fraction_shift", .unit = "1", .lower = -0.06, .upper = 0.06,
                   .log_scale = false, .absent = 0.0, .example = -0.03,
                   .description = "added to the fill solid fraction"}};
  // Denser: less seating; the seating offset carries through the rest of the test.
  e.signature = {{segment::seating, Direction::lowers},
                 {segment::early_loading, Direction::lowers},
                 {observable::bulk_density, Direction::raises},
                 {observable::peak_strain, Direction::lowers},
                 {observable::residual_strain, Direction::lowers}};
  return e;
}

}  // namespace graincal::diagnosis
