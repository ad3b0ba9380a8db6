#pragma once
// A calibration job as plain data: tests (measurement + scenario), free parameters,
// objective and optimizer settings. Loaded from TOML by io/config.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/curve.hpp"
#include "core/executor.hpp"
#include "core/frame_compliance.hpp"
#include "core/scenario.hpp"
#include "numerics/optimizer.hpp"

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
  // Lateral pressure ratio K measured on an instrumented side wall over the loading above
  // half the target force (core/wall_pressure.hpp); 0: not measured.
  double measured_lateral_pressure_ratio = 0;
  // Base load cell over piston force over the same loading rows; 0: not measured.
  double measured_base_to_piston_ratio = 0;
  // Bulk density of the filled sample: a levelled bed's weighed mass / (pi D^2 / 4 fill_height_m);
  // 0: the same with sample_mass_kg where the test is filled by mass, else not measured.
  double measured_bulk_density_kg_m3 = 0;
  // The machine's travel fitted to a blank test and already subtracted from `measured`
  // (the simulated piston sits on a rigid frame then, and compliance_m_per_n stays 0).
  std::optional<FrameCompliance> frame;
  std::filesystem::path blank_test_path;
};

struct ObjectiveSettings {
  int grid_points = 40;        // per branch
  double loading_weight = 1.0;
  double unloading_weight = 1.0;
  // The grid starts this far above the preload force so that seating noise stays out.
  double loading_start_fraction = 0.1;  // of (target - preload); curves are aligned there
  // Weight of a measured lateral pressure ratio: its residual is sqrt(w) (K_sim - K) / K,
  // against a branch's sqrt(w / n) (d_sim - d) / d_peak per grid point.
  double lateral_pressure_ratio_weight = 1.0;
  double base_to_piston_ratio_weight = 1.0;  // the same for a measured base/piston ratio
};

// The [sensitivity] section of a job: a study over the job's [[free]] parameters, in their
// unit box (bounds and log/linear scale as for the fit). Only the fields of `method` are used.
struct SensitivitySettings {
  std::string method = "morris";         // oat | morris | sobol | grid | profile
  std::vector<std::string> observables;  // names from known_observables(); empty: all
  std::uint64_t seed = 1;                // of the Morris trajectories and the Sobol shift
  std::vector<double> center;            // oat / profile: physical values; empty: the [[free]] starts
  double step_unit = 0.1;                // oat: central-difference half-width on the unit box
  std::size_t trajectories = 4;          // morris
  std::size_t levels = 4;                // morris: p, even
  std::size_t base_samples = 16;         // sobol: n, a power of two
  std::size_t bootstrap = 200;           // sobol
  std::vector<std::size_t> axes;         // grid: levels per parameter (full factorial), or
  std::vector<std::vector<double>> points;  // grid: listed points, physical values
  std::size_t profile_points = 7;        // profile: grid values per parameter
  bool reoptimize = false;               // profile: re-fit the others at each grid value
  int reoptimize_evaluations = 20;       // profile: budget of each inner fit
};

// The [diagnosis] table of a job: the budget of `calib diagnose` (its options override each)
// and, in [diagnosis.selfcheck], the planted cases of `calib diagnose --selfcheck`.
struct DiagnosisJobSettings {
  int evaluations = 8;            // predictions per candidate fit (each runs tests x seeds simulations)
  int baseline_evaluations = 12;  // the baseline fit's budget when the run folder has no result.json
  int noise_replicates = 12;      // replicates of the packing-noise band (0: each prediction's own)
  // The search of every diagnosis fit: "lm" (least squares) or "regression" (the regression
  // search of numerics/regression_search.hpp, which never differences two runs).
  std::string algorithm = "lm";
  // When two models explain the data equally, simulate the variant tests (a second diameter,
  // a second bed height) among the extra tests that could decide (DecisiveTestSettings).
  bool variant_tests = true;
  struct SelfCheck {
    std::vector<std::string> effects;  // planted cases (empty: every effect the engine supports)
    bool include_null = true;
    // Leave one effect out: each planted and withheld from the candidates (the verdict must be
    // an unexplained gap, never another effect as the full explanation).
    std::vector<std::string> withheld;
    // Packing seed of the synthetic lab (+ test index), or, equal to the job's only packing
    // seed, the model's own fill for every test.
    std::uint32_t lab_packing_seed = 9001;
    // The lab also reads K on an instrumented side wall and the base/piston force ratio.
    bool measure_wall_forces = false;
    // Each case's diagnosis starts from a `calib fit` of its synthetic lab (from the job's
    // [[free]] start values), as a user's does; false: from the truth (cheaper, less honest).
    bool start_from_fit = true;
    // A case whose lab's frame has a compliance also records a blank run of that frame, which
    // is fitted and subtracted from its tests as [apparatus] blank_test does.
    bool blank_test = false;
    std::map<std::string, double> planted;  // effect parameter -> planted value (else its example)
  } selfcheck;
};

struct CalibrationJob {
  std::string name;
  std::filesystem::path source_path;
  std::filesystem::path run_dir;
  std::string engine = "liggghts";  // liggghts | native
  int mpi_ranks = 1;
  int parallel_runs = 2;            // simulations at once (local executor)
  ExecutorSettings executor;        // [executor]: local pool or Slurm
  std::vector<std::uint32_t> packing_seeds{1, 2, 3};
  std::vector<TestCase> tests;
  std::vector<FreeParameter> free;
  ObjectiveSettings objective;
  OptimizerSettings optimizer;
  std::optional<SensitivitySettings> sensitivity;  // present when the job has [sensitivity]
  DiagnosisJobSettings diagnosis;
  bool has_selfcheck = false;  // the job has [diagnosis.selfcheck]: its tests may omit `measurement`
};

// The evaluator's N: simulations at once, parallel_runs locally, max_queued under Slurm.
int simulations_at_once(const CalibrationJob& job);
// Switches the executor ("local" or "slurm", as calib's --executor); throws ConfigError for
// another word. A job switched to Slurm without an [executor] table gets the defaults.
void set_executor_kind(CalibrationJob& job, const std::string& kind);

// Sets the scenario field a target names ("particle.shear_modulus_pa",
// "particle_particle.static_friction", ...); throws ConfigError for an unknown target.
void set_target(Scenario& scenario, const std::string& target, double value);
double get_target(const Scenario& scenario, const std::string& target);
// Whether a target is a field of the material file: "<table>.<field>" names field <field> of
// table [<table>] (particle, wall, particle_particle, particle_wall). The others (compliance,
// plasticity, cohesion) are settings of the scenario. Throws ConfigError for an unknown target.
bool is_material_target(const std::string& target);
// The SI unit of a target ("Pa", "m/N", "kg/m3", or "1" for a ratio or coefficient).
std::string target_unit(const std::string& target);
const std::vector<std::string>& known_targets();

}  // namespace graincal
