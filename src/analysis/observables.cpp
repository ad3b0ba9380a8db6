#include "analysis/observables.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "numerics/statistics.hpp"

namespace graincal {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

void require_nonempty(const Curve& curve) {
  if (curve.size() == 0 || curve.force_n.size() != curve.size())
    throw std::invalid_argument("observables: empty or inconsistent curve");
}

std::size_t peak_row(const TimeSeries& series) {
  if (series.size() == 0) throw std::invalid_argument("observables: empty time series");
  return peak_force_index(series.piston_force_n);
}

}  // namespace

double vertical_stress_pa(double force_n, const Oedometer& apparatus) {
  return force_n / cross_section_area_m2(apparatus);
}

double engineering_strain(double displacement_m, const Oedometer& apparatus) {
  return displacement_m / apparatus.fill_height_m;
}

std::size_t peak_force_index(const std::vector<double>& force_n) {
  return static_cast<std::size_t>(std::max_element(force_n.begin(), force_n.end()) - force_n.begin());
}

double displacement_at_force_m(const Curve& curve, double target_force_n) {
  require_nonempty(curve);
  const auto& f = curve.force_n;
  const auto& d = curve.displacement_m;
  if (f[0] >= target_force_n) return d[0];
  for (std::size_t i = 1; i < curve.size(); ++i)
    if (f[i] >= target_force_n) return d[i - 1] + (target_force_n - f[i - 1]) * (d[i] - d[i - 1]) / (f[i] - f[i - 1]);
  return nan;
}

double strain_at_force(const Curve& curve, const Oedometer& apparatus, double target_force_n) {
  return engineering_strain(displacement_at_force_m(curve, target_force_n), apparatus);
}

double secant_modulus_pa(const Curve& curve, const Oedometer& apparatus) {
  require_nonempty(curve);
  const std::size_t p = peak_force_index(curve.force_n);
  const double strain = engineering_strain(curve.displacement_m[p], apparatus);
  return strain > 0 ? vertical_stress_pa(curve.force_n[p], apparatus) / strain : nan;
}

double unloading_modulus_pa(const Curve& curve, const Oedometer& apparatus, double top_fraction) {
  require_nonempty(curve);
  if (!(top_fraction > 0 && top_fraction <= 1))
    throw std::invalid_argument("unloading_modulus_pa: top_fraction must be in (0, 1]");
  const std::size_t p = peak_force_index(curve.force_n);
  const double peak = curve.force_n[p];
  const double lowest = *std::min_element(curve.force_n.begin() + static_cast<std::ptrdiff_t>(p), curve.force_n.end());
  const double cutoff = peak - top_fraction * (peak - lowest);
  std::size_t end = p;
  while (end < curve.size() && curve.force_n[end] >= cutoff) ++end;
  // Slope in force-displacement, scaled: d sigma / d eps = (dF / dd) H / A.
  return least_squares_slope(curve.displacement_m, curve.force_n, p, end) * apparatus.fill_height_m /
         cross_section_area_m2(apparatus);
}

double residual_strain(const Curve& curve, const Oedometer& apparatus) {
  require_nonempty(curve);
  return engineering_strain(curve.displacement_m.back(), apparatus);
}

double hysteresis_area_j(const Curve& curve) {
  require_nonempty(curve);
  double work = 0;
  for (std::size_t i = 1; i < curve.size(); ++i)
    work += 0.5 * (curve.force_n[i] + curve.force_n[i - 1]) * (curve.displacement_m[i] - curve.displacement_m[i - 1]);
  return work;
}

double youngs_from_constrained_modulus_pa(double constrained_modulus_pa, double lateral_ratio) {
  const double k = lateral_ratio;
  return constrained_modulus_pa * (1 - 2 * k * k / (1 + k));
}

std::vector<double> incremental_youngs_modulus_pa(const TimeSeries& series, const Oedometer& apparatus,
                                                  Stage stage) {
  std::vector<double> moduli;
  const int wanted = static_cast<int>(stage);
  for (std::size_t i = 0; i + 1 < series.size(); ++i) {
    if (series.stage[i] != wanted || series.stage[i + 1] != wanted) continue;
    const double z0 = series.piston_z_m[i], z1 = series.piston_z_m[i + 1];
    const double travel = z0 - z1;
    const double d_vertical = vertical_stress_pa(series.piston_force_n[i + 1], apparatus) -
                              vertical_stress_pa(series.piston_force_n[i], apparatus);
    const double d_lateral = lateral_pressure_pa(series.wall_radial_force_n[i + 1], z1, apparatus) -
                             lateral_pressure_pa(series.wall_radial_force_n[i], z0, apparatus);
    if (travel == 0 || d_vertical == 0) {
      moduli.push_back(nan);
      continue;
    }
    const double height = 0.5 * (z0 + z1);
    moduli.push_back(youngs_from_constrained_modulus_pa(height * d_vertical / travel, d_lateral / d_vertical));
  }
  return moduli;
}

double lateral_pressure_ratio_at_peak(const TimeSeries& series, const Oedometer& apparatus) {
  const std::size_t p = peak_row(series);
  return lateral_pressure_pa(series.wall_radial_force_n[p], series.piston_z_m[p], apparatus) /
         vertical_stress_pa(series.piston_force_n[p], apparatus);
}

double base_to_piston_force_ratio_at_peak(const TimeSeries& series) {
  const std::size_t p = peak_row(series);
  return series.base_force_n[p] / series.piston_force_n[p];
}

double bulk_density_after_fill_kg_m3(const SimulationResult& result, const Oedometer& apparatus) {
  const double height = result.bed_height_after_fill_m > 0 ? result.bed_height_after_fill_m : apparatus.fill_height_m;
  return result.particle_mass_kg / (cross_section_area_m2(apparatus) * height);
}

double porosity_after_fill(const SimulationResult& result, const Oedometer& apparatus,
                           double particle_density_kg_m3) {
  return 1 - bulk_density_after_fill_kg_m3(result, apparatus) / particle_density_kg_m3;
}

Curve compression_curve(const TimeSeries& series) {
  Curve curve;
  double start_z = nan;
  for (std::size_t i = 0; i < series.size(); ++i) {
    const auto stage = static_cast<Stage>(series.stage[i]);
    if (stage != Stage::loading && stage != Stage::unloading) continue;
    if (std::isnan(start_z)) start_z = series.piston_z_m[i];
    curve.time_s.push_back(series.time_s[i]);
    curve.displacement_m.push_back(start_z - series.piston_z_m[i]);
    curve.force_n.push_back(series.piston_force_n[i]);
  }
  return curve;
}

}  // namespace graincal
