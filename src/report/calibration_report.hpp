#pragma once
// The files of `calib fit`: result.json, the curves, the fit plot, the calibrated material and report.md.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "study/calibration.hpp"

namespace graincal {

nlohmann::json to_json(const CalibrationJob& job, const CalibrationResult& result);

// A test's name as it appears in its files' names (fit_<stem>.png): [A-Za-z0-9_-], others '_'.
std::string test_file_stem(const std::string& name);

// Writes result.json, curves_<test>.csv, the plot (PNG through gnuplot, when present), the
// calibrated material (material_calibrated.toml and .liggghts) and report.md.
void write_calibration_outputs(const CalibrationJob& job, const CalibrationResult& result,
                               const std::filesystem::path& out_dir);

}  // namespace graincal
