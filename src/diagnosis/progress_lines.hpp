#pragma once
// The diagnosis's events as the text lines `calib diagnose` prints ("diagnosis: ...").
#include <chrono>
#include <functional>
#include <string>

#include "diagnosis/observer.hpp"

namespace graincal::diagnosis {

class ProgressLines final : public DiagnosisObserver {
 public:
  explicit ProgressLines(std::function<void(const std::string&)> sink) : sink_(std::move(sink)) {}
  void stage_started(const std::string& stage, std::size_t index, std::size_t count) override;
  void prediction_scored(const PredictionEvent& e) override;
  void baseline_fitted(const DiagnosisResult& d) override;
  void scan_point(const ScanPointEvent& e) override;
  void fit_finished(const FitEvent& e) override;
  void baseline_projected(const DiagnosisResult& d) override;
  void lottery_drawn(const Candidate& c) override;
  void holdout_baseline_started() override;
  void holdout_fitted(const Candidate& c, double heldout_before) override;

 private:
  void say(const std::string& line) const { sink_("diagnosis: " + line); }
  std::function<void(const std::string&)> sink_;
  // The current fit and when it started, for its pace; when the last event came.
  std::string fit_;
  std::chrono::steady_clock::time_point fit_started_, last_event_ = std::chrono::steady_clock::now();
  // The whole diagnosis's time left as the last finished fit estimated it, and when.
  double whole_minutes_left_ = -1;
  std::chrono::steady_clock::time_point whole_estimated_at_;
};

}  // namespace graincal::diagnosis
