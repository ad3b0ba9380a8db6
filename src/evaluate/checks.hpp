#pragma once
// The checks every run makes and reports: time step against the Rayleigh time, quasi-static
// loading, force balance, porosity after filling, and contact overlaps.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal {

struct RunChecks {
  double timestep_rayleigh_fraction = 0;  // dt / T_R of the smallest grain
  double max_kinetic_energy_ratio = 0;    // KE / work done by the piston, loading above 20 % of target
  double inertial_number = 0;             // I = (v/H) d sqrt(rho / sigma) at peak (GDR MiDi 2004)
  double max_force_balance_error = 0;     // |F_piston + W - F_base - F_wall| / (F_piston + W), windowed
  double fill_porosity = 0;
  double max_overlap_ratio = 0;
  double mean_overlap_ratio = 0;
  std::vector<std::string> warnings;
};

// Quasi-static loading: inertial number below this (GDR MiDi 2004).
inline constexpr double kMaxInertialNumber = 1e-3;

// I = (v / H) d sqrt(rho / sigma): strain rate, mean grain diameter, vertical stress.
double inertial_number(const Scenario& scenario, double piston_speed_m_s, double bed_height_m, double stress_pa);

// The piston speed-up (simulated speed / lab speed) that puts a test at `lab_speed_m_s` at
// inertial number `target` under `stress_pa` in the scenario's bed, rounded down to two
// significant digits and never below 1.
double quasi_static_speedup(const Scenario& scenario, double lab_speed_m_s, double stress_pa, double target);

// Force balance is averaged over windows of `window_rows` output rows: single rows ring as
// contacts open and close, which is dynamics, not an error of the balance.
RunChecks check_run(const Scenario& scenario, const SimulationResult& result, int window_rows = 25);
nlohmann::json to_json(const RunChecks& checks);

}  // namespace graincal
