// Particle-wall friction distinct from particle-particle friction: mu_w = ratio * mu_s.
// The steel cylinder carries part of the piston load by friction (Janssen 1895), so the
// ratio sets the base/piston force ratio and the mean stress in the bed.
#include "diagnosis/effects/registry.hpp"

namespace graincal::diagnosis {
namespace {

constexpr const char* kRatio = "wall_friction_ratio";

class WallFriction final : public Effect {
 public:
  WallFriction() {
    name = "wall_friction";
    description = "particle-wall friction differs from particle-particle friction";
    parameters = {{.name = kRatio, .unit = "1", .lower = 0.25, .upper = 4.0, .log_scale = true, .absent = 1.0,
                   .example = 0.45, .description = "mu_wall / mu_s"}};
    // More wall friction: less load reaches the base, a stiffer-looking bed.
    signature = {{observable::base_piston_ratio, Direction::lowers},
                 {observable::lateral_stress_ratio, Direction::raises},
                 {segment::early_loading, Direction::lowers},
                 {segment::late_loading, Direction::lowers},
                 {observable::peak_strain, Direction::lowers}};
  }
  // particle_wall.static_friction *= ratio: the ratio is taken against the baseline's own wall
  // friction, so that ratio = 1 (absent) is the baseline exactly; in a job whose friction
  // parameter sets both pairs it is mu_wall / mu_s, as the effect defines it (also in the fill
  // material when the job fills with the candidate).
  void apply(Scenario& s, const ParamValues& values) const override {
    s.material.particle_wall.static_friction *= value(values);
    if (!s.numerics.fill.fill_with_reference_material)
      s.fill_material.particle_wall.static_friction = s.material.particle_wall.static_friction;
  }
  // The wall friction enters the fill only when the job fills with the candidate material.
  bool refills(const FillSettings& fill) const override { return !fill.fill_with_reference_material; }
};

}  // namespace

std::unique_ptr<Effect> make_wall_friction_effect() { return std::make_unique<WallFriction>(); }

}  // namespace graincal::diagnosis
