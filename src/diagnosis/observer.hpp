#pragma once
// What a running diagnosis tells whoever watches it, one call per event; the search itself
// formats nothing. ProgressLines (diagnosis/progress_lines.hpp) turns the events into the
// lines `calib diagnose` prints.
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace graincal::diagnosis {

struct Candidate;
struct DiagnosisResult;

// One point of a candidate's parameter scan.
struct ScanPointEvent {
  std::string candidate;
  std::size_t index = 0, count = 0;  // 0-based index among `count` points
  std::vector<std::pair<std::string, double>> values;  // the fit's free parameters, in their order
  double objective = 0;
  std::vector<std::pair<std::string, double>> largest_parts;  // feature, its share of the objective (descending)
};

// A finished fit (a candidate's, a pair's or a second descent), with where the diagnosis stands.
struct FitEvent {
  const Candidate* candidate = nullptr;
  std::size_t fits_done = 0, fits_planned = 0;
  std::string best_label;
  double best_objective = 0;
  double minutes_left = 0;  // at the pace so far
};

// One evaluated prediction of a fit (a scan point or a step of the descent).
struct PredictionEvent {
  std::string fit;           // the fitted effects joined by " + ", or "baseline"
  std::size_t index = 0;     // 1-based within the fit
  std::size_t budget = 0;    // the fit's planned predictions (scan and descent), about
  double objective = 0;
  double best_objective = 0;  // the lowest of the fit so far
};

class DiagnosisObserver {
 public:
  virtual ~DiagnosisObserver() = default;
  // A stage of diagnosis/stages/ starts (1-based index among `count`).
  virtual void stage_started(const std::string& /*stage*/, std::size_t /*index*/, std::size_t /*count*/) {}
  virtual void prediction_scored(const PredictionEvent& /*e*/) {}
  virtual void baseline_fitted(const DiagnosisResult& /*d*/) {}
  virtual void scan_point(const ScanPointEvent& /*e*/) {}
  virtual void fit_finished(const FitEvent& /*e*/) {}
  // The baseline moved to the baseline parameters of a candidate's refit.
  virtual void baseline_projected(const DiagnosisResult& /*d*/) {}
  virtual void lottery_drawn(const Candidate& /*c*/) {}
  virtual void holdout_baseline_started() {}
  virtual void holdout_fitted(const Candidate& /*c*/, double /*heldout_before*/) {}
};

}  // namespace graincal::diagnosis
