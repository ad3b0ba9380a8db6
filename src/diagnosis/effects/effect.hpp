#pragma once
// An Effect: a named extension of the baseline DEM model with a few parameters of its own,
// the residual signature it is expected to leave when it is present in the lab but missing
// from the model, and its behaviour: how it changes a Scenario (or, for an exact effect, a
// predicted test), what it needs of an engine, and whether it refills the bed. Each effect is
// one file in this folder and one line in effects/list.hpp; the diagnosis and the engine model
// loop over the registry and name none of them.
#include <string>
#include <vector>

#include "core/engine_capability.hpp"
#include "core/job.hpp"
#include "core/scenario.hpp"
#include "diagnosis/curves.hpp"
#include "diagnosis/parameters.hpp"

namespace graincal::diagnosis {

// Residual features: the curve segments and the observables (core/observable_registry.hpp).
namespace segment {
inline constexpr const char* seating = "seating";
inline constexpr const char* early_loading = "early_loading";
inline constexpr const char* late_loading = "late_loading";
inline constexpr const char* first_unloading = "first_unloading";
inline constexpr const char* unloading_tail = "unloading_tail";
inline const std::vector<std::string>& all() {
  static const std::vector<std::string> names{seating, early_loading, late_loading, first_unloading,
                                              unloading_tail};
  return names;
}
}  // namespace segment

// How increasing an effect's (first) parameter from its absent value moves a feature:
// the displacement of a segment, or the value of an observable.
enum class Direction { raises, lowers };

struct SignatureEntry {
  std::string feature;  // a segment or an observable name
  Direction direction;
};

class Effect {
 public:
  virtual ~Effect() = default;

  std::string name;
  std::string description;
  std::vector<ParamSpec> parameters;
  std::vector<SignatureEntry> signature;
  // true when every value of the (first) parameter means a new fill: the misfit then jumps
  // between any two values, and a refit starts from a scan instead (DiagnosisSettings).
  bool changes_packing = false;

  // Exact effects are engine-independent: they transform a predicted test (transform) and
  // the curve observables are derived again. The others change the simulated Scenario (apply).
  virtual bool exact() const { return false; }
  virtual void transform(TestCurves& /*test*/, const ParamValues& /*values*/) const {}
  // Changes `s` for the effect at `values` (its parameters; a missing one is absent). Throws
  // ConfigError for a value or a scenario it cannot realise.
  virtual void apply(Scenario& /*s*/, const ParamValues& /*values*/) const {}
  // How a laboratory's recording carries an exact effect that the simulation does not (the
  // self-check's synthetic lab): changes the recorded scenario. Default: nothing.
  virtual void record_in_lab(Scenario& /*recorded*/, const ParamValues& /*values*/) const {}
  // What an engine must support to simulate apply()'s scenarios (Engine::supports).
  virtual std::vector<EngineCapability> required_capabilities() const { return {}; }
  // Whether every value of its parameter refills a bed filled as `fill` says (the packing
  // lottery judges such a candidate). Default: changes_packing.
  virtual bool refills(const FillSettings& /*fill*/) const { return changes_packing; }
  // Why the job's measurements are already corrected for this effect (so it is no
  // candidate), or empty. Default: never.
  virtual std::string corrected_in(const std::vector<TestCase>& /*tests*/) const { return {}; }
  // Why the effect cannot be tried on these tests (empty: it can), e.g. clumps on a levelled bed.
  virtual std::string cannot_run(const std::vector<TestCase>& /*tests*/) const { return {}; }

  // Can this effect move `feature` in the direction `needed`? Two-sided effects (absent
  // value inside the bounds) move their features either way.
  bool can_move(const std::string& feature, Direction needed) const;
  bool moves(const std::string& feature) const;
  // The value of parameter `index` in `values`, or its absent value.
  double value(const ParamValues& values, std::size_t index = 0) const;
};

}  // namespace graincal::diagnosis
