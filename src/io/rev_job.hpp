#pragma once
// The REV job file of `calib rev`: the cuboid chamber, the thickness series and the packing
// seeds of the pea REV study (seeds/pea_rev_uniaxial_compression_brief.md). Every error
// names the file, the line and the field.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/chamber.hpp"
#include "io/config.hpp"

namespace graincal {

struct RevJob {
  std::string name;
  std::filesystem::path source_path;
  std::filesystem::path run_dir;
  int parallel_runs = 2;
  std::string engine = "native";  // or "liggghts"
  ChamberTest base;  // its chamber.thickness_m and packing_seed are set per run
  std::vector<double> thicknesses_m{0.008, 0.021, 0.033, 0.044};
  std::vector<std::uint32_t> packing_seeds{1, 2, 3, 4, 5};
  ChamberAnalysisSettings analysis;
  // A thickness is representative when it and every thicker one agree with the thickest within
  // equivalence_margin of its mean, shown at this level (analysis/rev_decision.hpp).
  double significance = 0.05;
  double equivalence_margin = 0.1;
};

RevJob load_rev_job(const std::filesystem::path& path);

// The tables a REV job file accepts, for config_sections() (docs/job-reference.md).
const std::vector<ConfigSection>& rev_job_sections();

}  // namespace graincal
