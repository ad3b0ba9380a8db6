#pragma once
// `calib micromacro`: the micro-macro check of seeds/micro_macro_elastic_constants.txt on the
// native kernel or LIGGGHTS (the job's engine). For each k_n and k_t / k_n of the job a triaxial test (native/triaxial.hpp)
// gives Young's modulus and Poisson's ratio from its initial slopes; each is set beside the
// Voigt and best-fit estimates from the specimen's own contacts N, volume V and mean radius r,
// as E r / (2 k_n) and nu, with the RMS deviation from each formula. Each case is kept in its
// folder under run_dir/cases (study/kept_runs.hpp), so a killed study resumes.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/micromacro.hpp"
#include "io/micromacro_job.hpp"
#include "study/kept_runs.hpp"

namespace graincal {

struct MicroMacroCase {
  double normal_stiffness_n_per_m = 0;
  double stiffness_ratio = 0;
  KeptRun run;
  TriaxialResult result;
  InitialSlopes measured;
  ElasticConstants voigt, best_fit;
  // E r / (2 k_n), the paper's dimensionless modulus, of E.
  double dimensionless(double youngs_modulus_pa) const;
};

// RMS over the cases of one k_n (or all: normal_stiffness_n_per_m = 0) of the simulation's
// minus a formula's E r / (2 k_n) and nu.
struct MicroMacroDeviation {
  double normal_stiffness_n_per_m = 0;
  std::size_t cases = 0;
  double voigt_modulus = 0, best_fit_modulus = 0;
  double voigt_poisson = 0, best_fit_poisson = 0;
};

struct MicroMacroStudy {
  MicroMacroJob job;
  std::string engine;  // the engine and its version, as the cases' keys name it
  std::vector<MicroMacroCase> cases;  // k_n-major, ratios ascending
  std::vector<MicroMacroDeviation> deviations;  // one per k_n, then all together
  double wall_time_s = 0;
  std::size_t simulated = 0, reused = 0, failed = 0;
  nlohmann::json to_json() const;
};

MicroMacroStudy run_micromacro_study(const MicroMacroJob& job, const std::function<void(const std::string&)>& progress = {});

std::string format_micromacro_study(const MicroMacroStudy& study);

// micromacro.json, micromacro_table.csv (one row per case) and curves/<case>.csv (the loading
// series) in job.run_dir.
void write_micromacro_files(const MicroMacroStudy& study);

}  // namespace graincal
