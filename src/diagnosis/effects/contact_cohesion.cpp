// Cohesion: moist or oily seed sticks. The SJKR model (LIGGGHTS `cohesion sjkr`,
// cohesion_model_sjkr.h; Johnson, Kendall and Roberts 1971, Proc. R. Soc. A 324:301, simplified)
// adds an attraction F = k A over each contact's area A, grain-grain and grain-wall, with k the
// cohesion energy density. k = 0 is the cohesionless baseline.
#include "diagnosis/effects/registry.hpp"

namespace graincal::diagnosis {
namespace {

constexpr const char* kEnergyDensity = "cohesion_energy_density";

class ContactCohesion final : public Effect {
 public:
  ContactCohesion() {
    name = "contact_cohesion";
    description = "cohesive contacts (SJKR energy density): grains stick, the bed recovers less on unloading";
    // Above ~4e6 J/m3 the CI-scale bed lost grains (8e6: lost atoms in every packing).
    parameters = {{.name = kEnergyDensity, .unit = "J/m3", .lower = 0.0, .upper = 4e6, .log_scale = false,
                   .absent = 0.0, .example = 2e6, .description = "SJKR cohesion energy density k"}};
    // Grains stick to the steel too: the wall carries more of the load and its attraction
    // lowers the radial pressure it reads; the bed springs back less at the low forces of the
    // unloading tail. Measured on LIGGGHTS (tests/unit/test_cohesion_effect.cpp).
    signature = {{observable::base_piston_ratio, Direction::lowers},
                 {observable::lateral_stress_ratio, Direction::lowers},
                 {segment::unloading_tail, Direction::raises},
                 {observable::residual_strain, Direction::raises},
                 {observable::hysteresis_area, Direction::raises}};
  }
  void apply(Scenario& s, const ParamValues& values) const override { s.cohesion_energy_density_j_m3 = value(values); }
  std::vector<EngineCapability> required_capabilities() const override { return {EngineCapability::cohesion}; }
};

}  // namespace

std::unique_ptr<Effect> make_contact_cohesion_effect() { return std::make_unique<ContactCohesion>(); }

}  // namespace graincal::diagnosis
