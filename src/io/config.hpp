#pragma once
// TOML input files: materials, apparatus, protocol, particles, numerics and the calibration
// job. Every error names the file, the line and the field.
#include <filesystem>
#include <string>
#include <vector>

#include "core/job.hpp"
#include "core/scenario.hpp"

namespace graincal {

MaterialSet load_material_file(const std::filesystem::path& path);

// Loads a calibration job. Relative paths inside it are relative to the job file.
// Reads the measured curves too (Instron CSV).
CalibrationJob load_job_file(const std::filesystem::path& path);

// The sections a job shares with `calib synth` / `calib run`: the base scenario of a test.
Scenario load_scenario_file(const std::filesystem::path& path);

// One kind of table the readers accept and every field it allows: the very lists the readers
// check each table against (an unknown field is an error). The headings are those of
// docs/job-reference.md, which documents every field (tests/unit/test_job_reference.cpp).
struct ConfigSection {
  std::string heading;            // e.g. "[apparatus]", "[[test]]", "top level (job file)"
  std::vector<std::string> keys;  // the fields it accepts, sub-tables included
};
const std::vector<ConfigSection>& config_sections();

class Section;
// The [particles] reader of jobs, for the other files that describe grains (io/rev_job.hpp).
SizeDistribution read_particles_section(const Section& s);
// A path written in a file, relative to that file's folder unless absolute.
std::filesystem::path resolve_relative_to(const std::filesystem::path& base_file, const std::string& relative);

}  // namespace graincal
