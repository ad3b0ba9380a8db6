#include "core/wall_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graincal {

double cross_section_area_m2(const Oedometer& apparatus) {
  if (apparatus.is_chamber()) return apparatus.chamber.width_m * apparatus.chamber.thickness_m;
  return std::numbers::pi * apparatus.diameter_m * apparatus.diameter_m / 4;
}

double lateral_pressure_pa(double wall_radial_force_n, double bed_height_m, const Oedometer& apparatus) {
  const double perimeter_m = apparatus.is_chamber() ? 2 * (apparatus.chamber.width_m + apparatus.chamber.thickness_m)
                                                    : std::numbers::pi * apparatus.diameter_m;
  return wall_radial_force_n / (perimeter_m * bed_height_m);
}

namespace {
// Sums num(k) and den(k) over the loading rows at or above `from_fraction` of the peak piston
// force whose piston height is known; returns their ratio (NaN when no row qualifies).
template <class Num, class Den>
double loading_ratio(const TimeSeries& series, double from_fraction, Num num, Den den) {
  double peak = 0;
  for (std::size_t k = 0; k < series.size(); ++k)
    if (series.stage[k] == static_cast<int>(Stage::loading)) peak = std::max(peak, series.piston_force_n[k]);
  double top = 0, bottom = 0;
  for (std::size_t k = 0; k < series.size(); ++k) {
    if (series.stage[k] != static_cast<int>(Stage::loading) || series.piston_force_n[k] < from_fraction * peak) continue;
    if (!(series.piston_z_m[k] > 0)) continue;
    top += num(k);
    bottom += den(k);
  }
  return bottom > 0 ? top / bottom : std::nan("");
}
}  // namespace

double lateral_pressure_ratio_loading(const TimeSeries& series, const Oedometer& apparatus, double from_fraction) {
  const double area = cross_section_area_m2(apparatus);
  return loading_ratio(
      series, from_fraction,
      [&](std::size_t k) { return lateral_pressure_pa(series.wall_radial_force_n[k], series.piston_z_m[k], apparatus); },
      [&](std::size_t k) { return series.piston_force_n[k] / area; });
}

double base_to_piston_ratio_loading(const TimeSeries& series, double from_fraction) {
  return loading_ratio(
      series, from_fraction, [&](std::size_t k) { return series.base_force_n[k]; },
      [&](std::size_t k) { return series.piston_force_n[k]; });
}

}  // namespace graincal
