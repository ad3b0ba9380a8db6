#include "analysis/observable_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include "analysis/observables.hpp"

namespace graincal {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Median of the finite values (NaN if none): the per-step modulus is noisy where the stress
// barely moves between two output rows, and the median ignores those few rows.
double finite_median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return nan;
  const std::size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(mid)));
}

}  // namespace

const std::vector<ObservableInfo>& known_observables() {
  using K = ObservableKind;
  static const std::vector<ObservableInfo> list = {
      {"nrmse", K::fit, "1", "fit/objective.hpp evaluate_objective: nrmse of the mean replicate curve vs the measurement"},
      {"peak_displacement_m", K::compression, "m", "displacement_at_force_m(compression_curve, target_force_n)"},
      {"peak_strain", K::compression, "1", "strain_at_force(compression_curve, target_force_n): d / H_fill"},
      {"secant_modulus_pa", K::compression, "Pa", "secant_modulus_pa: sigma_peak / eps_peak"},
      {"unloading_modulus_pa", K::compression, "Pa", "unloading_modulus_pa: EN 1991-4 Annex C, first 30 % of unloading"},
      {"incremental_modulus_pa", K::compression, "Pa",
       "median over loading steps of incremental_youngs_modulus_pa (per-step E with the lateral ratio)"},
      {"residual_strain", K::compression, "1", "residual_strain: strain at the end of unloading"},
      {"hysteresis_area_j", K::compression, "J", "hysteresis_area_j: loading work minus recovered work"},
      {"lateral_ratio_k", K::compression, "1", "lateral_pressure_ratio_at_peak: K = sigma_lateral / sigma_z"},
      {"base_piston_ratio", K::compression, "1", "base_to_piston_force_ratio_at_peak"},
      {"porosity", K::packing, "1", "porosity_after_fill: 1 - rho_bulk / rho_particle"},
      {"bulk_density_kg_m3", K::packing, "kg/m3", "bulk_density_after_fill_kg_m3: m / (A h_fill)"},
  };
  return list;
}

std::optional<ObservableInfo> find_observable(const std::string& name) {
  for (const auto& o : known_observables())
    if (o.name == name) return o;
  return std::nullopt;
}

std::string to_string(ObservableKind kind) {
  switch (kind) {
    case ObservableKind::packing: return "packing";
    case ObservableKind::compression: return "compression";
    case ObservableKind::fit: return "fit";
  }
  return "unknown";
}

double replicate_observable(const std::string& name, const SimulationResult& result, const Scenario& scenario) {
  const Oedometer& a = scenario.apparatus;
  const double target = scenario.protocol.target_force_n;
  if (name == "porosity") return porosity_after_fill(result, a, scenario.fill_material.particle.density_kg_m3);
  if (name == "bulk_density_kg_m3") return bulk_density_after_fill_kg_m3(result, a);
  if (name == "lateral_ratio_k") return lateral_pressure_ratio_at_peak(result.series, a);
  if (name == "base_piston_ratio") return base_to_piston_force_ratio_at_peak(result.series);
  if (name == "incremental_modulus_pa") return finite_median(incremental_youngs_modulus_pa(result.series, a, Stage::loading));
  const Curve curve = compression_curve(result.series);
  if (name == "peak_displacement_m") return displacement_at_force_m(curve, target);
  if (name == "peak_strain") return strain_at_force(curve, a, target);
  if (name == "secant_modulus_pa") return secant_modulus_pa(curve, a);
  if (name == "unloading_modulus_pa") return unloading_modulus_pa(curve, a);
  if (name == "residual_strain") return residual_strain(curve, a);
  if (name == "hysteresis_area_j") return hysteresis_area_j(curve);
  throw std::invalid_argument("not a per-replicate observable: '" + name + "'");
}

}  // namespace graincal
