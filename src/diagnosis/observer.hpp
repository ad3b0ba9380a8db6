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

class DiagnosisObserver {
 public:
  virtual ~DiagnosisObserver() = default;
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
