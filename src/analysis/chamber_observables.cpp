#include "analysis/chamber_observables.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "analysis/observables.hpp"
#include "core/result.hpp"
#include "numerics/statistics.hpp"

namespace graincal {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double kGravity_m_s2 = 9.81;  // as the native kernel's gravity

// sigma_z linear interpolation of `values` along the rising branch at sigma_z = target.
double at_pressure(const ChamberBranch& b, const std::vector<double>& values, double target) {
  for (std::size_t i = 1; i < b.size(); ++i)
    if (b.sigma_z_pa[i - 1] <= target && b.sigma_z_pa[i] >= target) {
      const double span = b.sigma_z_pa[i] - b.sigma_z_pa[i - 1];
      const double w = span > 0 ? (target - b.sigma_z_pa[i - 1]) / span : 0;
      return values[i - 1] + w * (values[i] - values[i - 1]);
    }
  return nan;
}

std::vector<double> ratio(const std::vector<double>& a, const std::vector<double>& b) {
  std::vector<double> out;
  for (std::size_t i = 0; i < a.size(); ++i) out.push_back(b[i] > 0 ? a[i] / b[i] : nan);
  return out;
}

std::vector<double> mean_lateral(const ChamberBranch& b) {
  std::vector<double> out;
  for (std::size_t i = 0; i < b.size(); ++i) out.push_back(0.5 * (b.lateral_x_pa[i] + b.lateral_y_pa[i]));
  return out;
}

}  // namespace

LateralRatios lateral_ratios_at(const ChamberBranch& loading, double sigma_z_pa) {
  return {at_pressure(loading, ratio(loading.lateral_x_pa, loading.sigma_z_pa), sigma_z_pa),
          at_pressure(loading, ratio(loading.lateral_y_pa, loading.sigma_z_pa), sigma_z_pa)};
}

ChamberObservables observe_chamber(const ChamberResult& r, const CuboidChamber& c, const ChamberAnalysisSettings& settings) {
  const ChamberSeries& s = r.series;
  const double area = c.width_m * c.thickness_m;
  std::size_t first = s.size(), peak = s.size(), last = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s.stage[i] == static_cast<int>(Stage::loading) && first == s.size() && s.lid_force_n[i] / area >= settings.seating_pressure_pa)
      first = i;
    if (s.stage[i] == static_cast<int>(Stage::loading)) peak = i;
    if (s.stage[i] == static_cast<int>(Stage::unloading)) last = i + 1;
  }
  if (first >= s.size() || peak >= s.size() || last <= peak + 1)
    throw std::invalid_argument("chamber observables: the result has no loading and unloading branch");
  ChamberObservables o;
  o.porosity = r.fill_porosity;
  o.seated_height_m = s.lid_z_m[first];
  const auto branch = [&](std::size_t from, std::size_t to) {
    ChamberBranch b;
    for (std::size_t i = from; i < to; ++i) {
      const double h = s.lid_z_m[i];
      b.volumetric_strain.push_back((o.seated_height_m - h) / o.seated_height_m);
      b.sigma_z_pa.push_back(s.lid_force_n[i] / area);
      b.lateral_x_pa.push_back(0.5 * (s.wall_normal_force_n[0][i] + s.wall_normal_force_n[1][i]) / (c.thickness_m * h));
      b.lateral_y_pa.push_back(0.5 * (s.wall_normal_force_n[2][i] + s.wall_normal_force_n[3][i]) /
                               (c.width_m * (h - c.wall_floor_gap_m)));
    }
    return b;
  };
  o.loading = branch(first, peak + 1);
  o.unloading = branch(peak, last);  // from the peak row on
  o.peak_sigma_z_pa = o.loading.sigma_z_pa.back();
  o.peak_strain = o.loading.volumetric_strain.back();

  // First part of unloading: until sigma_z has dropped by the fraction of the whole drop.
  const ChamberBranch& u = o.unloading;
  double lowest = o.peak_sigma_z_pa;
  for (double v : u.sigma_z_pa) lowest = std::min(lowest, v);
  const double cutoff = o.peak_sigma_z_pa - settings.unloading_fraction * (o.peak_sigma_z_pa - lowest);
  std::size_t end = 0;
  while (end < u.size() && u.sigma_z_pa[end] >= cutoff) ++end;
  // Fewer than three rows: the output interval does not resolve the first part of unloading.
  if (end >= 3) {
    o.unloading_constrained_modulus_pa = least_squares_slope(u.volumetric_strain, u.sigma_z_pa, 0, end);
    o.unloading_lateral_ratio = least_squares_slope(u.sigma_z_pa, mean_lateral(u), 0, end);
    o.effective_modulus_pa = youngs_from_constrained_modulus_pa(o.unloading_constrained_modulus_pa, o.unloading_lateral_ratio);
  } else {
    o.unloading_constrained_modulus_pa = o.unloading_lateral_ratio = o.effective_modulus_pa = nan;
  }
  const LateralRatios at = lateral_ratios_at(o.loading, settings.ratio_pressure_pa);
  o.k_x = at.k_x;
  o.k_y = at.k_y;

  // The per-step modulus of the brief, E = H (d sigma_z / d v)(1 - 2 k_L^2 / (1 + k_L)) with
  // H = H0, over windows of sigma_z along loading.
  const ChamberBranch& l = o.loading;
  const std::vector<double> lateral = mean_lateral(l);
  for (double low = settings.seating_pressure_pa; low < o.peak_sigma_z_pa; low += settings.step_pressure_pa) {
    std::size_t a = 0;
    while (a < l.size() && l.sigma_z_pa[a] < low) ++a;
    std::size_t b = a;
    while (b < l.size() && l.sigma_z_pa[b] < low + settings.step_pressure_pa) ++b;
    if (b - a < 3) continue;
    const double m = least_squares_slope(l.volumetric_strain, l.sigma_z_pa, a, b);
    const double k = least_squares_slope(l.sigma_z_pa, lateral, a, b);
    o.step_moduli.push_back({low + 0.5 * settings.step_pressure_pa, youngs_from_constrained_modulus_pa(m, k)});
  }

  const double weight = r.particle_mass_kg * kGravity_m_s2;
  o.peak_force_balance_error =
      std::fabs(s.base_force_n[peak] + s.wall_vertical_force_n[peak] - s.lid_force_n[peak] - weight) / s.lid_force_n[peak];
  return o;
}

}  // namespace graincal
