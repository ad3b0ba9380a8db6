#pragma once
// `calib diagnose` as a library call: the diagnosis of a calibration job on its engine, from
// the fit's result.json (or a short baseline fit first), or its self-check on planted effects.
// The job's [diagnosis] table sets the budget; the options override it. What it writes is the
// report layer's (report/diagnosis_report.hpp); the writers it needs on the way come in.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "diagnosis/confirm.hpp"
#include "diagnosis/diagnosis.hpp"
#include "diagnosis/selfcheck.hpp"
#include "evaluate/evaluator.hpp"
#include "evaluate/progress.hpp"
#include "study/calibration.hpp"

namespace graincal::diagnosis {

struct DiagnoseJobOptions {
  std::optional<int> evaluations, baseline_evaluations, noise_replicates;  // over [diagnosis]
  bool selfcheck = false;
  std::optional<std::vector<std::string>> selfcheck_effects;  // over [diagnosis.selfcheck]
  std::optional<bool> include_null;
  std::optional<std::vector<std::string>> withheld;  // over [diagnosis.selfcheck] withheld
  std::filesystem::path baseline_file;  // the fit's result.json (default <run_dir>/result/result.json)
  std::optional<ParamValues> baseline;  // given baseline values instead (a self-check's truth)
  std::string command;                  // the command line, for the self-check's synthetic CSVs
  // Writes a short baseline fit's outputs (report/calibration_report.hpp) and a self-check
  // case's report (report/diagnosis_report.hpp); empty: none.
  std::function<void(const CalibrationResult&, const CalibrationJob&)> write_baseline_fit;
  std::function<void(const DiagnosisResult&, const std::filesystem::path&)> write_case_report;
  // Multi-fidelity: re-score the baseline and the two leading candidates on this evaluator's
  // engine (a reference such as LIGGGHTS behind a fast exploring engine); null: none.
  Evaluator* confirm_evaluator = nullptr;
};

struct DiagnoseJobResult {
  std::optional<DiagnosisResult> diagnosis;  // set unless a self-check ran
  std::optional<SelfCheckResult> selfcheck;
  std::optional<Confirmation> confirmation;  // with DiagnoseJobOptions::confirm_evaluator
  std::string budget_text;      // the DEM budget in words
  std::string baseline_source;  // where the baseline came from
  int evaluations = 0;          // per candidate fit, as used
  int predictions = 0, failed_predictions = 0;
};

DiagnoseJobResult diagnose_job(const CalibrationJob& job, const DiagnoseJobOptions& options, Evaluator& evaluator,
                               ProgressBoard& board, const std::filesystem::path& selfcheck_dir);

}  // namespace graincal::diagnosis
