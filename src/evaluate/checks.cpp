#include "evaluate/checks.hpp"

#include "core/wall_pressure.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace graincal {
namespace {
constexpr double kGravity = 9.81;
// Thresholds for warnings, with their reasons.
constexpr double kMaxTimestepFraction = 0.3;   // the seeds use 0.25 of the Rayleigh time
// Kinetic energy against the piston work during loading. Measured on the 100 mm sunflower bed:
// at most 4.3e-4 in healthy runs; 2e-3 to 6e-3 where the bed heated numerically (restitution
// 0.375 and 0.2 at 0.25 T_R: KE rose to 1.5e-2 and 9.8e-2 J against 8e-6 J, in LIGGGHTS and
// in the native kernel alike; at 0.21 T_R the same run stayed cold).
constexpr double kMaxKineticRatio = 1e-3;
constexpr double kMaxForceBalance = 0.02;      // the acceptance limit of the calibration issue
constexpr double kMeanOverlapWarning = 0.03;   // Hertz is a small-strain theory: a few % of R
constexpr double kMaxOverlapWarning = 0.10;
}  // namespace

double inertial_number(const Scenario& s, double piston_speed_m_s, double bed_height_m, double stress_pa) {
  return piston_speed_m_s / bed_height_m * 2 * s.sizes.mean_radius_m() * std::sqrt(s.material.particle.density_kg_m3 / stress_pa);
}

double quasi_static_speedup(const Scenario& s, double lab_speed_m_s, double stress_pa, double target) {
  const double at_lab_speed = inertial_number(s, lab_speed_m_s, s.apparatus.fill_height_m, stress_pa);
  const double speedup = target / at_lab_speed;
  const double unit = std::pow(10.0, std::floor(std::log10(speedup)) - 1);  // two significant digits
  return std::max(1.0, std::floor(speedup / unit) * unit);
}

RunChecks check_run(const Scenario& s, const SimulationResult& r, int window_rows) {
  RunChecks c;
  c.timestep_rayleigh_fraction = r.rayleigh_time_s > 0 ? r.timestep_s / r.rayleigh_time_s : 0;
  c.fill_porosity = r.fill_porosity;
  c.max_overlap_ratio = r.max_overlap_ratio;
  c.mean_overlap_ratio = r.mean_overlap_ratio;
  const auto& t = r.series;
  const double weight = r.particle_mass_kg * kGravity;
  const double target = s.protocol.target_force_n;

  // Kinetic energy against the piston's work, during loading above 20 % of the target.
  double work = 0;
  for (std::size_t k = 1; k < t.size(); ++k) {
    if (t.stage[k] < static_cast<int>(Stage::preload)) continue;
    const double dz = t.piston_z_m[k - 1] - t.piston_z_m[k];
    if (t.stage[k] <= static_cast<int>(Stage::loading)) work += 0.5 * (t.piston_force_n[k] + t.piston_force_n[k - 1]) * dz;
    if (t.stage[k] == static_cast<int>(Stage::loading) && t.piston_force_n[k] > 0.2 * target && work > 0)
      c.max_kinetic_energy_ratio = std::max(c.max_kinetic_energy_ratio, t.kinetic_energy_j[k] / work);
  }

  // Windowed force balance over quasi-static loading rows.
  std::vector<std::size_t> rows;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t.stage[k] == static_cast<int>(Stage::loading) && t.piston_force_n[k] > 0.2 * target) rows.push_back(k);
  for (std::size_t start = 0; start + static_cast<std::size_t>(window_rows) <= rows.size(); start += window_rows) {
    double piston = 0, base = 0, wall = 0;
    for (int w = 0; w < window_rows; ++w) {
      const std::size_t k = rows[start + w];
      piston += t.piston_force_n[k];
      base += t.base_force_n[k];
      wall += t.wall_vertical_force_n[k];
    }
    piston /= window_rows;
    base /= window_rows;
    wall /= window_rows;
    c.max_force_balance_error = std::max(c.max_force_balance_error, std::abs(piston + weight - base - wall) / (piston + weight));
  }

  // Inertial number at peak: strain rate v/H, mean grain diameter, vertical stress.
  const double area = cross_section_area_m2(s.apparatus);
  const double speed = s.protocol.loading_speed_m_s * s.numerics.piston_speedup;
  const double height = r.bed_height_after_fill_m > 0 ? r.bed_height_after_fill_m : s.apparatus.fill_height_m;
  c.inertial_number = inertial_number(s, speed, height, target / area);

  if (c.timestep_rayleigh_fraction > kMaxTimestepFraction)
    c.warnings.push_back(fmt::format("time step is {:.2f} of the Rayleigh time (above {:.2f})", c.timestep_rayleigh_fraction,
                                     kMaxTimestepFraction));
  if (c.inertial_number > kMaxInertialNumber)
    c.warnings.push_back(fmt::format("inertial number {:.2g} > {:.0e}: loading is not quasi-static; lower piston_speedup",
                                     c.inertial_number, kMaxInertialNumber));
  if (c.max_kinetic_energy_ratio > kMaxKineticRatio)
    c.warnings.push_back(fmt::format(
        "kinetic energy reached {:.2g} of the piston work during loading: the bed is not quasi-static (a bed that "
        "heats up under a slow piston is numerically unstable: lower numerics.timestep_rayleigh_fraction, which "
        "restitution below ~0.5 needs at 0.25)",
        c.max_kinetic_energy_ratio));
  if (c.max_force_balance_error > kMaxForceBalance)
    c.warnings.push_back(fmt::format("force balance off by {:.1f} % at quasi-static states", 100 * c.max_force_balance_error));
  if (c.mean_overlap_ratio > kMeanOverlapWarning || c.max_overlap_ratio > kMaxOverlapWarning)
    c.warnings.push_back(fmt::format(
        "overlaps reach {:.1f} % (max) and {:.1f} % (mean) of the grain radius at peak load: Hertz theory assumes a few "
        "percent; results at this load are outside its range",
        100 * c.max_overlap_ratio, 100 * c.mean_overlap_ratio));
  return c;
}

nlohmann::json to_json(const RunChecks& c) {
  return {{"timestep_rayleigh_fraction", c.timestep_rayleigh_fraction},
          {"max_kinetic_energy_ratio", c.max_kinetic_energy_ratio},
          {"inertial_number", c.inertial_number},
          {"max_force_balance_error", c.max_force_balance_error},
          {"fill_porosity", c.fill_porosity},
          {"max_overlap_ratio", c.max_overlap_ratio},
          {"mean_overlap_ratio", c.mean_overlap_ratio},
          {"warnings", c.warnings}};
}

}  // namespace graincal
