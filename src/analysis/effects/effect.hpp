#pragma once
// An Effect: a named extension of the baseline DEM model with a few parameters of its own,
// and the residual signature it is expected to leave when it is present in the lab but
// missing from the model. Each effect lives in its own file in this folder and is listed
// once, in registry.cpp.
#include <functional>
#include <string>
#include <vector>

#include "analysis/diagnosis_curves.hpp"
#include "analysis/diagnosis_parameters.hpp"

namespace graincal::diagnosis {

// Residual features: the curve segments and the observables (diagnosis_curves.hpp).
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

struct Effect {
  std::string name;
  std::string description;
  std::vector<ParamSpec> parameters;
  std::vector<SignatureEntry> signature;
  // Set for effects that are exact and engine-independent: they transform predicted curves
  // (and re-derive the curve observables). Empty: the DiagnosisModel must implement them.
  std::function<void(TestCurves&, const ParamValues&)> exact_transform;
  // true when every value of the (first) parameter means a new fill: the misfit then jumps
  // between any two values, and a refit starts from a scan instead (DiagnosisSettings).
  bool changes_packing = false;

  // Can this effect move `feature` in the direction `needed`? Two-sided effects (absent
  // value inside the bounds) move their features either way.
  bool can_move(const std::string& feature, Direction needed) const;
  bool moves(const std::string& feature) const;
};

}  // namespace graincal::diagnosis
