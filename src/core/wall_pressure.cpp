#include "core/wall_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graincal {

double lateral_pressure_ratio_loading(const TimeSeries& series, const Oedometer& apparatus, double from_fraction) {
  double peak = 0;
  for (std::size_t k = 0; k < series.size(); ++k)
    if (series.stage[k] == static_cast<int>(Stage::loading)) peak = std::max(peak, series.piston_force_n[k]);
  const double area = std::numbers::pi * apparatus.diameter_m * apparatus.diameter_m / 4;
  double horizontal = 0, vertical = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (series.stage[k] != static_cast<int>(Stage::loading) || series.piston_force_n[k] < from_fraction * peak) continue;
    if (!(series.piston_z_m[k] > 0)) continue;
    horizontal += series.wall_radial_force_n[k] / (std::numbers::pi * apparatus.diameter_m * series.piston_z_m[k]);
    vertical += series.piston_force_n[k] / area;
  }
  return vertical > 0 ? horizontal / vertical : std::nan("");
}

}  // namespace graincal
