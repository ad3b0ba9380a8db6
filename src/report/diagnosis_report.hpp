#pragma once
// The diagnosis report: Markdown for people, JSON for tools, CSV of the residuals and the
// per-feature gap, and gnuplot PNGs drawn from those CSVs.
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "diagnosis/diagnosis.hpp"
#include "study/diagnose_job.hpp"

namespace graincal::diagnosis {

struct ReportSettings {
  std::string gnuplot = "gnuplot";  // executable; empty: write the scripts, draw nothing
  std::string title = "Diagnosis of the sim-to-real gap";
};

struct ReportFiles {
  std::filesystem::path markdown, json, residuals_csv, features_csv, features_png, residuals_png;
  bool plots_drawn = false;
  std::string plot_message;  // why plots are missing, when they are
};

nlohmann::json to_json(const DiagnosisResult& d);

// The ranked candidate table (Markdown): one row per fitted candidate in rank order,
// then the candidates not fitted with the reason.
std::string candidate_table_markdown(const DiagnosisResult& d);
// The decisive-test section (empty when no two models tie): the suggestion and every extra
// test's predictions.
std::string decisive_markdown(const DiagnosisResult& d);

std::string report_markdown(const DiagnosisResult& d, const ReportSettings& settings, const ReportFiles& files);

// Writes everything into `directory` (created if needed).
ReportFiles write_report(const DiagnosisResult& d, const std::filesystem::path& directory,
                         const ReportSettings& settings = {});

// What `calib diagnose` leaves: the report (with the evaluation budget and the run counts) as
// Markdown and JSON in `out_dir`, or, for a self-check, selfcheck.md there. Returns the text
// the command prints.
struct RunCounts {
  int simulations_run = 0, cache_hits = 0;
  double wall_time_s = 0;
};
std::string write_diagnose_job_outputs(const CalibrationJob& job, const DiagnoseJobResult& result, const RunCounts& counts,
                                       const std::filesystem::path& out_dir);

}  // namespace graincal::diagnosis
