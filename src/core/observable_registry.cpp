#include "core/observable_registry.hpp"

#include <algorithm>

namespace graincal {

const std::vector<ObservableInfo>& observable_registry() {
  using K = ObservableKind;
  namespace o = observable;
  static const std::vector<ObservableInfo> list = {
      {o::nrmse, K::fit, "1", "analysis/objective.hpp evaluate_objective: nrmse of the mean replicate curve vs the measurement", ""},
      {o::peak_displacement_m, K::compression, "m", "displacement_at_force_m(compression_curve, target_force_n)", ""},
      {o::peak_strain_at_target, K::compression, "1", "strain_at_force(compression_curve, target_force_n): d / H_fill", ""},
      {o::secant_modulus_pa, K::compression, "Pa", "secant_modulus_pa: sigma_peak / eps_peak", ""},
      {o::unloading_modulus_pa, K::compression, "Pa",
       "unloading_modulus_pa: EN 1991-4 Annex C, least-squares slope over the samples of the first 30 % of unloading", ""},
      {o::incremental_modulus_pa, K::compression, "Pa",
       "median over loading steps of incremental_youngs_modulus_pa (per-step E with the lateral ratio)", ""},
      {o::residual_strain_at_end, K::compression, "1", "residual_strain: strain at the last sample of unloading", ""},
      {o::hysteresis_area_j, K::compression, "J", "hysteresis_area_j: loading work minus recovered work", ""},
      {o::lateral_ratio_k_at_peak, K::compression, "1", "lateral_pressure_ratio_at_peak: K = sigma_lateral / sigma_z at the peak row", ""},
      {o::base_piston_ratio_at_peak, K::compression, "1", "base_to_piston_force_ratio_at_peak: F_base / F_piston at the peak row", ""},
      {o::porosity, K::packing, "1", "porosity_after_fill: 1 - rho_bulk / rho_particle", ""},
      {o::bulk_density_kg_m3, K::packing, "kg/m3", "bulk_density_after_fill_kg_m3: m / (A h_fill)", ""},
      {o::peak_strain, K::diagnosis, "1", "derive_curve_observables: the displacement at the top loading grid force / H0", ""},
      {o::unloading_modulus, K::diagnosis, "Pa",
       "derive_curve_observables: secant (dF / A) / (dd / H0) over the first 30 % of the unloading force drop on the grid", ""},
      {o::residual_strain, K::diagnosis, "1", "derive_curve_observables: the displacement at the last unloading grid force / H0", ""},
      {o::hysteresis_area, K::diagnosis, "J", "derive_curve_observables: trapezoid integral of (d_unloading - d_loading) dF", ""},
      {o::lateral_stress_ratio, K::diagnosis, "1",
       "lateral_pressure_ratio_loading (core/wall_pressure.hpp): K over the loading above half the peak force",
       "lateral_pressure_ratio"},
      {o::base_piston_ratio, K::diagnosis, "1",
       "base_to_piston_ratio_loading (core/wall_pressure.hpp): F_base / F_piston over the same rows", "base_to_piston_ratio"},
      {o::bulk_density, K::diagnosis, "kg/m3", "m / (A H0): the fill's mass over its measured or settled height", ""},
  };
  return list;
}

const std::vector<ObservableInfo>& sensitivity_observables() {
  static const std::vector<ObservableInfo> list = [] {
    std::vector<ObservableInfo> out;
    for (const auto& o : observable_registry())
      if (o.kind != ObservableKind::diagnosis) out.push_back(o);
    return out;
  }();
  return list;
}

std::optional<ObservableInfo> find_observable(const std::string& name) {
  const auto& all = observable_registry();
  const auto it = std::find_if(all.begin(), all.end(), [&](const ObservableInfo& o) { return o.name == name; });
  if (it == all.end()) return std::nullopt;
  return *it;
}

std::string to_string(ObservableKind kind) {
  switch (kind) {
    case ObservableKind::packing: return "packing";
    case ObservableKind::compression: return "compression";
    case ObservableKind::fit: return "fit";
    case ObservableKind::diagnosis: return "diagnosis";
  }
  return "unknown";
}

}  // namespace graincal
