// Contact plasticity: the EEPA plasticity ratio lambda_p = 1 - k_loading / k_unloading of the
// normal contact (Morrissey 2013, PhD thesis, Edinburgh; Thakur et al. 2014, Powder Technol.
// 254:65). lambda_p = 0 is the elastic Hertz-Mindlin baseline.
#include "analysis/effects/registry.hpp"

namespace graincal::diagnosis {

Effect contact_plasticity_effect() {
  Effect e;
  e.name = "contact_plasticity";
  e.description = "elasto-plastic contacts (EEPA plasticity ratio): less elastic recovery on unloading";
  e.parameters = {{.name = "plasticity_ratio", .unit = "1", .lower = 0.0, .upper = 0.8,
                   .log_scale = false, .absent = 0.0, .example = 0.35,
                   .description = "EEPA lambda_p"}};
  // Less recovery: the unloading branch stays at larger displacement and is steeper.
  e.signature = {{segment::first_unloading, Direction::raises},
                 {segment::unloading_tail, Direction::raises},
                 {observable::residual_strain, Direction::raises},
                 {observable::unloading_modulus, Direction::raises},
                 {observable::hysteresis_area, Direction::raises}};
  return e;
}

}  // namespace graincal::diagnosis
