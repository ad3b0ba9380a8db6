#include "analysis/observable_set.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>

#include "analysis/observables.hpp"
#include "core/observable_registry.hpp"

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

double replicate_observable(const std::string& name, const SimulationResult& result, const Scenario& scenario) {
  const Oedometer& a = scenario.apparatus;
  const double target = scenario.protocol.target_force_n;
  if (name == observable::porosity) return porosity_after_fill(result, a, scenario.fill_material.particle.density_kg_m3);
  if (name == observable::bulk_density_kg_m3) return bulk_density_after_fill_kg_m3(result, a);
  if (name == observable::lateral_ratio_k_at_peak) return lateral_pressure_ratio_at_peak(result.series, a);
  if (name == observable::base_piston_ratio_at_peak) return base_to_piston_force_ratio_at_peak(result.series);
  if (name == observable::incremental_modulus_pa) return finite_median(incremental_youngs_modulus_pa(result.series, a, Stage::loading));
  const Curve curve = compression_curve(result.series);
  if (name == observable::peak_displacement_m) return displacement_at_force_m(curve, target);
  if (name == observable::peak_strain_at_target) return strain_at_force(curve, a, target);
  if (name == observable::secant_modulus_pa) return secant_modulus_pa(curve, a);
  if (name == observable::unloading_modulus_pa) return unloading_modulus_pa(curve, a);
  if (name == observable::residual_strain_at_end) return residual_strain(curve, a);
  if (name == observable::hysteresis_area_j) return hysteresis_area_j(curve);
  throw std::invalid_argument("not a per-replicate observable: '" + name + "'");
}

}  // namespace graincal
