// Machine compliance: the load frame, load cell and piston deform in series with the bed,
// so the recorded travel is d_measured = d + C F. With displacements zeroed at the preload
// force F0, the recorded curve is d + C (F - F0). This effect is exact and needs no engine:
// it transforms predicted curves, and the curve observables are derived again.
#include <algorithm>

#include "diagnosis/effects/registry.hpp"

namespace graincal::diagnosis {
namespace {

constexpr const char* kCompliance = "compliance";

class MachineCompliance final : public Effect {
 public:
  MachineCompliance() {
    name = "machine_compliance";
    description = "series spring of the load frame: recorded travel d + C (F - F0)";
    parameters = {{.name = kCompliance, .unit = "m/N", .lower = 0.0, .upper = 2e-6, .log_scale = false,
                   .absent = 0.0, .example = 4e-7, .description = "machine compliance C"}};
    signature = {{segment::early_loading, Direction::raises},
                 {segment::late_loading, Direction::raises},
                 {segment::first_unloading, Direction::raises},
                 {observable::peak_strain, Direction::raises},
                 {observable::unloading_modulus, Direction::lowers}};
  }
  bool exact() const override { return true; }
  void transform(TestCurves& test, const ParamValues& values) const override {
    const auto it = values.find(kCompliance);
    if (it == values.end()) return;
    const double c = it->second;  // m/N
    for (auto* branch : {&test.loading, &test.unloading})
      for (std::size_t i = 0; i < branch->size(); ++i)
        branch->displacement_m[i] += c * (branch->force_n[i] - test.zero_force_n);
    derive_curve_observables(test);
  }
  // A blank test's frame travel, subtracted from every curve, leaves no compliance to find.
  std::string corrected_in(const std::vector<TestCase>& tests) const override {
    const bool all = !tests.empty() && std::all_of(tests.begin(), tests.end(), [](const TestCase& t) { return t.frame.has_value(); });
    return all ? "every test's blank run was fitted and its frame travel subtracted" : "";
  }
  // A lab's frame adds the spring to the recorded travel (analysis/synthetic.hpp).
  void record_in_lab(Scenario& recorded, const ParamValues& values) const override {
    recorded.compliance_m_per_n += values.at(kCompliance);
  }
};

}  // namespace

std::unique_ptr<Effect> make_machine_compliance_effect() { return std::make_unique<MachineCompliance>(); }

}  // namespace graincal::diagnosis
