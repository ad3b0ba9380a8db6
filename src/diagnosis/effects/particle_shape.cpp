// Non-spherical shape: grains as clumps of aspect ratio alpha (length / width); alpha = 1 is
// the sphere baseline. Interlocking stiffens the bed as it densifies and locks in strain.
#include "diagnosis/effects/registry.hpp"

namespace graincal::diagnosis {
namespace {

constexpr const char* kAspectRatio = "aspect_ratio";

class ParticleShape final : public Effect {
 public:
  ParticleShape() {
    name = "particle_shape";
    description = "non-spherical grains (clump aspect ratio): stiffer late loading, more residual strain";
    parameters = {{.name = kAspectRatio, .unit = "1", .lower = 1.0, .upper = 2.5, .log_scale = false,
                   .absent = 1.0, .example = 1.6, .description = "clump length / width"}};
    signature = {{segment::late_loading, Direction::lowers},
                 {observable::peak_strain, Direction::lowers},
                 {observable::residual_strain, Direction::raises},
                 {observable::unloading_modulus, Direction::raises}};
    changes_packing = true;
  }
  void apply(Scenario& s, const ParamValues& values) const override {
    s.sizes.clump_aspect_ratio = value(values);
    // Clumps fill by mass only (a levelled bed would cut them): the job must give the mass.
    if (s.sizes.clumps() && s.sample_mass_kg <= 0)
      throw ConfigError("particle_shape: clumps need the fill mass of every test (sample_mass_kg)");
  }
  std::vector<EngineCapability> required_capabilities() const override { return {EngineCapability::multisphere_clumps}; }
  std::string cannot_run(const std::vector<TestCase>& tests) const override {
    for (const TestCase& t : tests)
      if (t.scenario.sample_mass_kg <= 0)
        return "clumps fill by mass, and test '" + t.name + "' has no sample_mass_kg (a levelled bed would cut them apart)";
    return {};
  }
};

}  // namespace

std::unique_ptr<Effect> make_particle_shape_effect() { return std::make_unique<ParticleShape>(); }

}  // namespace graincal::diagnosis
