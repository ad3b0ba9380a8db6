#pragma once
// What an engine returns: time series of the oedometer test plus run statistics.
#include <string>
#include <vector>

namespace graincal {

// Test stages written into every output row.
enum class Stage : int { fill = 0, approach = 1, preload = 2, loading = 3, unloading = 4 };

// One row per output interval. Forces are magnitudes in newtons, positive in compression:
// piston_force_n pushes down on the bed, base_force_n is what the base carries,
// wall_vertical_force_n the friction the side wall carries (upward on the bed),
// wall_radial_force_n the sum of the radial (normal) wall forces.
struct TimeSeries {
  std::vector<double> time_s;
  std::vector<int> stage;
  std::vector<double> piston_z_m;  // height of the piston face above the base
  std::vector<double> piston_force_n;
  std::vector<double> base_force_n;
  std::vector<double> wall_vertical_force_n;
  std::vector<double> wall_radial_force_n;
  std::vector<double> kinetic_energy_j;
  std::vector<double> bed_height_m;  // top of the highest particle
  std::size_t size() const { return time_s.size(); }
};

struct SimulationResult {
  TimeSeries series;
  std::size_t particle_count = 0;
  double particle_mass_kg = 0;   // total
  double fill_porosity = 0;      // after levelling, before loading
  double bed_height_after_fill_m = 0;
  double max_overlap_ratio = 0;  // max overlap / radius, over the whole test
  double mean_overlap_ratio = 0; // at peak load
  double timestep_s = 0;
  double rayleigh_time_s = 0;
  double steps = 0;
  double wall_time_s = 0;
  std::string engine;            // "liggghts" or "native"
  std::string engine_version;
};

}  // namespace graincal
