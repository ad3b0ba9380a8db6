// Initial packing density: a shift of the solid fraction of the bed before loading (the
// lab's filling is denser or looser than the simulated pour). It sets how much the bed
// seats under the first load, and the bulk density.
#include "diagnosis/effects/registry.hpp"

#include <algorithm>

namespace graincal::diagnosis {
namespace {

constexpr const char* kShift = "packing_fraction_shift";
constexpr double kShiftRange = 0.06;  // the parameter's bound either way

class PackingDensity final : public Effect {
 public:
  PackingDensity() {
    name = "packing_density";
    description = "initial solid fraction differs from the simulated fill: seating shift";
    parameters = {{.name = kShift, .unit = "1", .lower = -kShiftRange, .upper = kShiftRange, .log_scale = false,
                   .absent = 0.0, .example = -0.03, .description = "added to the fill solid fraction"}};
    // Denser: less seating; the seating offset carries through the rest of the test.
    signature = {{segment::seating, Direction::lowers},
                 {segment::early_loading, Direction::lowers},
                 {observable::bulk_density, Direction::raises},
                 {observable::peak_strain, Direction::lowers},
                 {observable::residual_strain, Direction::lowers}};
  }
  // The fill material's static friction (particle-particle and -wall) is scaled by
  // 1 - dphi / 0.06: dphi = +0.06 fills frictionless (the densest random packing), -0.06 with
  // twice the friction. A nominal map, not a measured one: the fitted shift is a label for
  // "filled denser/looser"; the bulk density observable shows the solid fraction it gave.
  void apply(Scenario& s, const ParamValues& values) const override {
    const double factor = std::max(0.0, 1 - value(values) / kShiftRange);
    s.fill_material.particle_particle.static_friction *= factor;
    s.fill_material.particle_wall.static_friction *= factor;
  }
  // Every shift is another fill material, whatever the fill settings.
  bool refills(const FillSettings& /*fill*/) const override { return true; }
};

}  // namespace

std::unique_ptr<Effect> make_packing_density_effect() { return std::make_unique<PackingDensity>(); }

}  // namespace graincal::diagnosis
