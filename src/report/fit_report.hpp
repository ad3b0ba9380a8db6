#pragma once
// report.md of `calib fit`: one page for a person, beside result.json.
#include <filesystem>
#include <string>

#include "study/calibration.hpp"

namespace graincal {

inline constexpr const char* kFitReportFile = "report.md";

// The page: per test its fit plot (fit_<test>.png in out_dir, or why there is none), the
// parameters with their 95 % intervals, whether each is pinned, the warnings, the next test to
// run, the cost, the estimate against the best single run where they differ, and links to the
// calibrated material's files. `material_files`: whether those were written beside it.
std::string fit_report_markdown(const CalibrationJob& job, const CalibrationResult& result,
                                const std::filesystem::path& out_dir, const std::string& utc_time,
                                bool material_files = true);

}  // namespace graincal
