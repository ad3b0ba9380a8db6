#pragma once
// The files of `calib sensitivity`: the report as JSON, its tables per observable kind and
// its plots (report/sensitivity_plots.hpp).
#include <filesystem>

#include <nlohmann/json.hpp>

#include "study/sensitivity_study.hpp"

namespace graincal {

nlohmann::json to_json(const SensitivityReport& report);

// Writes sensitivity.json, per-kind CSV/JSON tables (<method>_compression.*, <method>_packing.*),
// points.csv (every design point with seed means and scatter) and PNG plots through gnuplot.
void write_sensitivity_outputs(const SensitivityReport& report, const std::filesystem::path& out_dir);

}  // namespace graincal
