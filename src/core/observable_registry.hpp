#pragma once
// The one registry of named observables: every scalar graincal derives from a test (a
// measured or simulated curve, the wall and base forces, the fill), with its SI unit and its
// definition. The sensitivity study computes the per-replicate ones from a simulation's raw
// series (analysis/observable_set.hpp), the diagnosis the force-grid ones from measured and
// predicted curves alike (diagnosis/curves.hpp), and the fit objective takes the measured wall
// and base readings as residuals (analysis/objective.hpp). Each name has one definition;
// where two consumers need the same physical quantity sampled differently (the diagnosis on
// its force grid, the sensitivity study on the raw series), the names differ and say how.
#include <optional>
#include <string>
#include <vector>

namespace graincal {

enum class ObservableKind {
  packing,      // the bed after filling, per replicate: depends on parameters only when the fill does
  compression,  // the loading/unloading test of that bed, per replicate, from the raw series
  fit,          // the distance to the measurement (nrmse)
  diagnosis,    // on the diagnosis force grid (diagnosis/curves.hpp), for lab and model alike
};

// Observable names, for code that computes or reads one.
namespace observable {
// Per replicate, from the raw series (the sensitivity study).
inline constexpr const char* nrmse = "nrmse";
inline constexpr const char* peak_displacement_m = "peak_displacement_m";
inline constexpr const char* peak_strain_at_target = "peak_strain_at_target";
inline constexpr const char* secant_modulus_pa = "secant_modulus_pa";
inline constexpr const char* unloading_modulus_pa = "unloading_modulus_pa";
inline constexpr const char* incremental_modulus_pa = "incremental_modulus_pa";
inline constexpr const char* residual_strain_at_end = "residual_strain_at_end";
inline constexpr const char* hysteresis_area_j = "hysteresis_area_j";
inline constexpr const char* lateral_ratio_k_at_peak = "lateral_ratio_k";
inline constexpr const char* base_piston_ratio_at_peak = "base_piston_ratio_at_peak";
inline constexpr const char* porosity = "porosity";
inline constexpr const char* bulk_density_kg_m3 = "bulk_density_kg_m3";
// On the diagnosis force grid (the first four derived from the curves).
inline constexpr const char* peak_strain = "peak_strain";
inline constexpr const char* unloading_modulus = "unloading_modulus";
inline constexpr const char* residual_strain = "residual_strain";
inline constexpr const char* hysteresis_area = "hysteresis_area";
inline constexpr const char* lateral_stress_ratio = "lateral_stress_ratio_K";
inline constexpr const char* base_piston_ratio = "base_piston_ratio";
inline constexpr const char* bulk_density = "bulk_density";
}  // namespace observable

struct ObservableInfo {
  std::string name;
  ObservableKind kind;
  std::string unit;        // SI
  std::string definition;  // what it is, and the function that computes it
  // The [[test]] key under which a lab gives its measured value (and the fit objective names
  // its residual); empty: not a lab input.
  std::string test_key;
};

// Every observable, in a fixed order.
const std::vector<ObservableInfo>& observable_registry();
// Those a [sensitivity] study can ask for (kinds packing, compression and fit), in order.
const std::vector<ObservableInfo>& sensitivity_observables();
std::optional<ObservableInfo> find_observable(const std::string& name);
std::string to_string(ObservableKind kind);

}  // namespace graincal
