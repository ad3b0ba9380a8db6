#pragma once
// TOML input files: materials, apparatus, protocol, particles, numerics and the calibration
// job. Every error names the file, the line and the field.
#include <filesystem>

#include "core/job.hpp"
#include "core/scenario.hpp"

namespace graincal {

MaterialSet load_material_file(const std::filesystem::path& path);

// Loads a calibration job. Relative paths inside it are relative to the job file.
// Reads the measured curves too (Instron CSV).
CalibrationJob load_job_file(const std::filesystem::path& path);

// The sections a job shares with `calib synth` / `calib run`: the base scenario of a test.
Scenario load_scenario_file(const std::filesystem::path& path);

}  // namespace graincal
