#pragma once
// The job file of `calib micromacro`: the triaxial specimen, the linear contact springs and
// the sweep of k_n and k_t / k_n of seeds/micro_macro_elastic_constants.txt. Every error names
// the file, the line and the field.
#include <filesystem>
#include <string>
#include <vector>

#include "core/triaxial.hpp"
#include "io/config.hpp"

namespace graincal {

struct MicroMacroJob {
  std::string name;
  std::filesystem::path source_path;
  std::filesystem::path run_dir;
  int parallel_runs = 2;
  // "native" or "liggghts" (liggghts/triaxial_deck.hpp, from the native run's jammed gas).
  std::string engine = "native";
  TriaxialTest base;  // its contact's k_n and k_t / k_n are set per case
  // The paper's Fig. 1 (9 and 34 kN/m) and ratios 0.1 to 1.0.
  std::vector<double> normal_stiffnesses_n_per_m{9e3, 34e3};
  std::vector<double> stiffness_ratios{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0};
};

MicroMacroJob load_micromacro_job(const std::filesystem::path& path);

// The tables a micro-macro job file accepts, for config_sections() (docs/job-reference.md).
const std::vector<ConfigSection>& micromacro_job_sections();

}  // namespace graincal
