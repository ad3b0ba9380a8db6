#include "diagnosis/progress_lines.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "diagnosis/diagnosis.hpp"

namespace graincal::diagnosis {

void ProgressLines::stage_started(const std::string& stage, std::size_t index, std::size_t count) {
  last_event_ = std::chrono::steady_clock::now();
  say(fmt::format("stage {} of {}: {}", index, count, stage));
}

void ProgressLines::prediction_scored(const PredictionEvent& e) {
  const auto now = std::chrono::steady_clock::now();
  // A fit starts where the diagnosis's previous step ended (a DEM batch reports all its
  // predictions at once, when its parallel runs are done).
  if (e.fit != fit_ || e.index <= 1) {
    fit_ = e.fit;
    fit_started_ = last_event_;
  }
  last_event_ = now;
  const double elapsed = std::chrono::duration<double>(now - fit_started_).count();
  const double each = elapsed / static_cast<double>(e.index);
  const std::size_t left = e.budget > e.index ? e.budget - e.index : 0;
  // The whole diagnosis: the last finished fit's estimate, less the time since (known once a
  // candidate fit has finished).
  std::string whole;
  if (whole_minutes_left_ >= 0) {
    const double since = std::chrono::duration<double>(now - whole_estimated_at_).count() / 60;
    whole = fmt::format(", ~{:.0f} min in the diagnosis", std::max(0.0, whole_minutes_left_ - since));
  }
  say(fmt::format("{} prediction {} of ~{}: objective {:.4g} (best of this fit {:.4g}){}{}", e.fit, e.index, e.budget,
                  e.objective, e.best_objective,
                  each > 0 ? fmt::format("; {:.0f} s each, ~{:.1f} min left in this fit", each,
                                         each * static_cast<double>(left) / 60)
                           : "",
                  whole));
}

void ProgressLines::baseline_fitted(const DiagnosisResult& d) {
  say(fmt::format("baseline objective {:.4g} after {} predictions; {}", d.baseline.objective, d.baseline.evaluations,
                  d.null_verdict() ? "no flagged feature" : d.where_text));
}

void ProgressLines::scan_point(const ScanPointEvent& e) {
  std::string at;
  for (const auto& [name, value] : e.values) at += fmt::format(" {}={:.4g}", name, value);
  std::string largest;
  for (std::size_t i = 0; i < std::min<std::size_t>(3, e.largest_parts.size()); ++i)
    largest += fmt::format("{}{} {:.3g}", i ? ", " : "", e.largest_parts[i].first, e.largest_parts[i].second);
  say(fmt::format("{} scan point {} of {}:{} objective {:.4g} ({})", e.candidate, e.index + 1, e.count, at, e.objective,
                  largest));
}

void ProgressLines::fit_finished(const FitEvent& e) {
  last_event_ = std::chrono::steady_clock::now();
  whole_minutes_left_ = e.minutes_left;
  whole_estimated_at_ = last_event_;
  say(fmt::format("fit {} of ~{}: {} objective {:.4g} (gap {:+.0f} %); best so far {} {:.4g}; ~{:.0f} min left",
                  e.fits_done, std::max(e.fits_planned, e.fits_done), e.candidate->label, e.candidate->fit.objective,
                  -100 * e.candidate->reduction, e.best_label, e.best_objective, e.minutes_left));
}

void ProgressLines::baseline_projected(const DiagnosisResult& d) {
  say(fmt::format("baseline moved to the {} refit's baseline parameters (objective {:.4g}); candidates that did "
                  "not beat it are refitted from there",
                  d.baseline_projected_from, d.baseline.objective));
}

void ProgressLines::lottery_drawn(const Candidate& c) {
  say(fmt::format("packing lottery: {} {:.4g} against a new fill alone, at its baseline parameters, {:.4g} (best of "
                  "{}); p = {:.2g} that the best of {} new fills does as well",
                  c.label, c.fit.objective, c.lottery_best, c.lottery_beds, c.lottery_p, c.fit.evaluations));
}

void ProgressLines::holdout_baseline_started() { say("held-out: refitting the baseline on the fitting folds"); }

void ProgressLines::holdout_fitted(const Candidate& c, double heldout_before) {
  say(fmt::format("held-out: {} {:.4g} against the baseline's {:.4g} ({:+.0f} %)", c.label, c.heldout_after,
                  heldout_before, -100 * c.heldout_reduction));
}

}  // namespace graincal::diagnosis
