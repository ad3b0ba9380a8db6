#pragma once
// The job file of `calib sweep`: an engine, an apparatus (the dryer channel of
// seeds/mixed_flow_dryer_particle_motion.txt, the one kind a sweep runs so far), its grain,
// the flow's measurement, and the grid of wall and particle friction to run it over. Every
// error names the file, the line and the field.
#include <filesystem>
#include <string>
#include <vector>

#include "core/dryer.hpp"
#include "io/config.hpp"

namespace graincal {

struct DryerJob {
  std::string name;
  std::filesystem::path source_path;
  std::filesystem::path run_dir;
  int parallel_runs = 2;
  std::string engine = "native";  // or "liggghts" (serial runs: fix multisphere)
  DryerTest base;  // its wall and particle friction are set per case
  // The paper's Table 1: wall friction 0.1 to 0.9 x particle friction 0.1, 0.5, 0.9.
  std::vector<double> wall_frictions{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  std::vector<double> particle_frictions{0.1, 0.5, 0.9};
};

DryerJob load_dryer_job(const std::filesystem::path& path);

// The tables a sweep job file accepts, for config_sections() (docs/job-reference.md).
const std::vector<ConfigSection>& dryer_job_sections();

}  // namespace graincal
