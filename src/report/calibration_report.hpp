#pragma once
// The files of `calib fit`: result.json, the curves and the fit plot.
#include <filesystem>

#include <nlohmann/json.hpp>

#include "study/calibration.hpp"

namespace graincal {

nlohmann::json to_json(const CalibrationJob& job, const CalibrationResult& result);

// Writes result.json, curves_<test>.csv and the plot (PNG through gnuplot, when present).
void write_calibration_outputs(const CalibrationJob& job, const CalibrationResult& result,
                               const std::filesystem::path& out_dir);

}  // namespace graincal
