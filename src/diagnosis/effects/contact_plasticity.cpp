// Contact plasticity: the EEPA plasticity ratio lambda_p = 1 - k_loading / k_unloading of the
// normal contact (Morrissey 2013, PhD thesis, Edinburgh; Thakur et al. 2014, Powder Technol.
// 254:65). lambda_p = 0 is the elastic Hertz-Mindlin baseline.
#include "diagnosis/effects/registry.hpp"

namespace graincal::diagnosis {
namespace {

constexpr const char* kPlasticityRatio = "plasticity_ratio";

class ContactPlasticity final : public Effect {
 public:
  ContactPlasticity() {
    name = "contact_plasticity";
    description = "elasto-plastic contacts (EEPA plasticity ratio): less elastic recovery on unloading";
    parameters = {{.name = kPlasticityRatio, .unit = "1", .lower = 0.0, .upper = 0.8, .log_scale = false,
                   .absent = 0.0, .example = 0.35, .description = "EEPA lambda_p"}};
    // Less recovery: the unloading branch stays at larger displacement and is steeper.
    signature = {{segment::first_unloading, Direction::raises},
                 {segment::unloading_tail, Direction::raises},
                 {observable::residual_strain, Direction::raises},
                 {observable::unloading_modulus, Direction::raises},
                 {observable::hysteresis_area, Direction::raises}};
  }
  // The compression's normal contacts (LIGGGHTS `edinburgh`, liggghts/deck_writer.hpp).
  void apply(Scenario& s, const ParamValues& values) const override { s.contact_plasticity_ratio = value(values); }
  std::vector<EngineCapability> required_capabilities() const override { return {EngineCapability::plastic_contacts}; }
};

}  // namespace

std::unique_ptr<Effect> make_contact_plasticity_effect() { return std::make_unique<ContactPlasticity>(); }

}  // namespace graincal::diagnosis
