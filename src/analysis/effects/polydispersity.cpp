// Size polydispersity: relative standard deviation of the particle radius beyond the
// baseline's size distribution. Small grains fill the voids of large ones: a denser packing
// with more contacts per grain.
#include "analysis/effects/registry.hpp"

namespace graincal::diagnosis {

Effect polydispersity_effect() {
  Effect e;
  e.name = "polydispersity";
  e.description = "wider size distribution: denser packing, stiffer bed";
  e.parameters = {{.name = "size_spread", .unit = "1", .lower = 0.0, .upper = 0.5,
                   .log_scale = false, .absent = 0.0, .example = 0.25,
                   .description = "extra relative standard deviation of the radius"}};
  e.signature = {{observable::bulk_density, Direction::raises},
                 {segment::early_loading, Direction::lowers},
                 {segment::late_loading, Direction::lowers},
                 {observable::peak_strain, Direction::lowers}};
  e.changes_packing = true;
  return e;
}

}  // namespace graincal::diagnosis
