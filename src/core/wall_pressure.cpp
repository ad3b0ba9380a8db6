#include "core/wall_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graincal {

double cross_section_area_m2(const Oedometer& apparatus) {
  return std::numbers::pi * apparatus.diameter_m * apparatus.diameter_m / 4;
}

double lateral_pressure_pa(double wall_radial_force_n, double bed_height_m, const Oedometer& apparatus) {
  return wall_radial_force_n / (std::numbers::pi * apparatus.diameter_m * bed_height_m);
}

double lateral_pressure_ratio_loading(const TimeSeries& series, const Oedometer& apparatus, double from_fraction) {
  double peak = 0;
  for (std::size_t k = 0; k < series.size(); ++k)
    if (series.stage[k] == static_cast<int>(Stage::loading)) peak = std::max(peak, series.piston_force_n[k]);
  const double area = cross_section_area_m2(apparatus);
  double horizontal = 0, vertical = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (series.stage[k] != static_cast<int>(Stage::loading) || series.piston_force_n[k] < from_fraction * peak) continue;
    if (!(series.piston_z_m[k] > 0)) continue;
    horizontal += lateral_pressure_pa(series.wall_radial_force_n[k], series.piston_z_m[k], apparatus);
    vertical += series.piston_force_n[k] / area;
  }
  return vertical > 0 ? horizontal / vertical : std::nan("");
}

}  // namespace graincal
