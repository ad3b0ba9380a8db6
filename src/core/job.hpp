#pragma once
// A calibration job as plain data: tests (measurement + scenario), free parameters,
// objective and optimizer settings. Loaded from TOML by io/config.
#include <filesystem>
#include <string>
#include <vector>

#include "core/curve.hpp"
#include "core/scenario.hpp"

namespace graincal {

enum class Scale { linear, log };

// A free parameter; it sets every field named in targets (e.g. a friction shared by the
// particle-particle and particle-wall pairs).
struct FreeParameter {
  std::string name;
  std::vector<std::string> targets;
  double lower = 0, upper = 1;
  double start = 0;
  Scale scale = Scale::linear;
};

// One laboratory test: the measured curve and the scenario that reproduces it (packing
// seed set per replicate).
struct TestCase {
  std::string name;
  std::filesystem::path measurement_path;
  Curve measured;
  bool measured_is_synthetic = false;
  Scenario scenario;
};

struct ObjectiveSettings {
  int grid_points = 40;        // per branch
  double loading_weight = 1.0;
  double unloading_weight = 1.0;
  // The grid starts this far above the preload force so that seating noise stays out.
  double loading_start_fraction = 0.1;  // of (target - preload); curves are aligned there
};

struct OptimizerSettings {
  // lm (graincal's noise-robust least squares, the default) | bobyqa | neldermead | sbplx |
  // cobyla (NLopt local) | crs2 | isres | direct (NLopt global)
  std::string algorithm = "lm";
  int max_evaluations = 40;
  double relative_x_tolerance = 1e-3;  // on the unit box
  double relative_f_tolerance = 1e-4;
  double initial_step = 0.15;          // on the unit box
  unsigned random_seed = 1;
};
struct CalibrationJob {
  std::string name;
  std::filesystem::path source_path;
  std::filesystem::path run_dir;
  std::string engine = "liggghts";  // liggghts | native
  int mpi_ranks = 1;
  int parallel_runs = 2;            // simulations at once
  std::vector<std::uint32_t> packing_seeds{1, 2, 3};
  std::vector<TestCase> tests;
  std::vector<FreeParameter> free;
  ObjectiveSettings objective;
  OptimizerSettings optimizer;
};

// Sets the scenario field a target names ("particle.shear_modulus_pa",
// "particle_particle.static_friction", ...); throws ConfigError for an unknown target.
void set_target(Scenario& scenario, const std::string& target, double value);
double get_target(const Scenario& scenario, const std::string& target);
const std::vector<std::string>& known_targets();

}  // namespace graincal
