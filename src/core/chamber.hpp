#pragma once
// The cuboid chamber of the pea REV study (seeds/pea_rev_uniaxial_compression_brief.md):
// a box of steel walls, a lid from the top; what one test needs and what it returns, SI units.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal {

struct ChamberProtocol {
  double lid_speed_m_s = 0.35e-3 / 60;  // down to the target pressure and back up
  double target_pressure_pa = 100e3;    // lid force over the box's cross-section
  double end_pressure_pa = 1e3;         // unloading ends here
};

struct ChamberNumerics {
  double timestep_rayleigh_fraction = 0.25;
  double lid_speedup = 2000;  // simulated lid speed = lab speed * this
  double output_interval_s = 2e-4;
  // Random sequential insertion fills its column to this solid fraction of the pour's box.
  double insertion_volume_fraction = 0.2;
  double settle_time_s = 0.3;  // after the pour has fallen, and again after levelling
  double kinetic_energy_settled_j_per_particle = 1e-9;
  double wall_time_limit_s = 1800;
};

struct ChamberTest {
  MaterialSet material;
  SizeDistribution sizes;  // spheres
  CuboidChamber chamber;
  ChamberProtocol protocol;
  ChamberNumerics numerics;
  std::uint32_t packing_seed = 1;
};
// Every number of the test, for the run's cache key and its folder (hash of dump()).
nlohmann::json to_json(const ChamberTest& test);
// The time step on both engines: the fraction of the smallest grain's Rayleigh time.
double chamber_timestep_s(const ChamberTest& test);

// The pour of both engines: a random column over the pour's part of the width and the whole
// thickness, from the floor to column_top_m, of solid_m3 in grains (a bed of 0.6 solid to the
// fill height and 15 % more, so that the levelling has something to cut).
struct ChamberPour {
  double width_m = 0;  // from the x = -width/2 wall
  double solid_m3 = 0;
  double column_top_m = 0;  // at the numerics' insertion volume fraction
};
ChamberPour chamber_pour(const ChamberTest& test);

// How the REV study reads a test (analysis/chamber_observables.hpp).
struct ChamberAnalysisSettings {
  // The volumetric strain counts from the lid's height where sigma_z first reaches this (the
  // bed's surface seated under the lid), and the loading branch starts there.
  double seating_pressure_pa = 1e3;
  // EN 1991-4's "first part of unloading": from the peak until sigma_z has dropped by this
  // fraction of the whole unloading drop (as analysis/observables.hpp unloading_modulus_pa).
  double unloading_fraction = 0.3;
  double ratio_pressure_pa = 50e3;  // k_x and k_y are reported at this sigma_z of loading
  double step_pressure_pa = 10e3;   // the per-step modulus in windows of sigma_z this wide
};

// One row per output interval. Forces in newtons: lid_force_n pushes down on the bed,
// base_force_n the base carries, wall_normal_force_n[w] presses on wall w (order: x = -w/2,
// x = +w/2, y = -t/2, y = +t/2), wall_vertical_force_n the friction of all four walls (upward
// on the bed).
struct ChamberSeries {
  static constexpr int kWalls = 4;
  std::vector<double> time_s;
  std::vector<int> stage;  // Stage: fill, approach, loading, unloading
  std::vector<double> lid_z_m;
  std::vector<double> lid_force_n;
  std::vector<double> base_force_n;
  std::vector<double> wall_normal_force_n[kWalls];
  std::vector<double> wall_vertical_force_n;
  std::vector<double> kinetic_energy_j;
  std::size_t size() const { return time_s.size(); }
};

struct ChamberResult {
  ChamberSeries series;
  std::size_t particle_count = 0;
  double particle_mass_kg = 0;
  double solid_volume_m3 = 0;
  double fill_porosity = 0;  // of the levelled bed: 1 - solid / (width thickness fill_height)
  double max_overlap_ratio = 0;
  double timestep_s = 0;
  double steps = 0;
  double particle_steps = 0;
  double wall_time_s = 0;
};
nlohmann::json to_json(const ChamberResult& result);
ChamberResult chamber_result_from_json(const nlohmann::json& json);

// A calibration test in the chamber (a Scenario whose apparatus is the cuboid chamber) as the
// chamber test both engines run: the lid moves at the loading speed x piston_speedup to the
// target force over the box's cross-section and back to the end force's; the pour, the
// levelling and the settling as the REV study's; grains of the scenario's material. Throws
// ConfigError for a scenario the chamber cannot run (no chamber, clumps, an Effect the
// chamber does not model).
ChamberTest chamber_test_of(const Scenario& scenario);

// The chamber's series as an oedometer test's: the lid as the piston, the four walls' normal
// forces as the side wall's radial force, the bed height after the fill the fill height.
SimulationResult simulation_result_of(const ChamberResult& result, const Scenario& scenario);

}  // namespace graincal
