// Fill fabric: the lab filled the cylinder by another pour than the simulated one, here a
// drop from above the rim (a funnel or a scoop). Grains that land faster pack denser and with
// more contacts, at the same grains, sizes and contact law: less seating, a stiffer first
// loading and less travel to the peak.
#include "diagnosis/effects/registry.hpp"

namespace graincal::diagnosis {
namespace {

constexpr const char* kDropHeight = "extra_drop_height_m";

class FillFabric final : public Effect {
 public:
  FillFabric() {
    name = "fill_fabric";
    description = "the lab poured from higher than the simulated fill: a denser, stiffer fabric";
    // 1 m: a scoop emptied well above the rim; beyond it the grains' landing speed (4.4 m/s)
    // is more than a lab pour gives. What a drop does to a bed: docs/decisions/0013-fill-fabric-and-weighed-beds.md.
    parameters = {{.name = kDropHeight, .unit = "m", .lower = 0.0, .upper = 1.0, .log_scale = false, .absent = 0.0,
                   .example = 0.3, .description = "added to the job's pour drop height"}};
    signature = {{segment::seating, Direction::lowers},
                 {segment::early_loading, Direction::lowers},
                 {observable::bulk_density, Direction::raises},
                 {observable::peak_strain, Direction::lowers},
                 {observable::residual_strain, Direction::lowers}};
    changes_packing = true;
  }
  // Added to the job's own pour: the candidate is a pour from higher than the job describes.
  void apply(Scenario& s, const ParamValues& values) const override {
    s.numerics.fill.pour_drop_height_m += value(values);
  }
  // Every drop height is another fill, whatever the fill material.
  bool refills(const FillSettings& /*fill*/) const override { return true; }
};

}  // namespace

std::unique_ptr<Effect> make_fill_fabric_effect() { return std::make_unique<FillFabric>(); }

}  // namespace graincal::diagnosis
