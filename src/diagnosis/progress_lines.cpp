#include "diagnosis/progress_lines.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "diagnosis/diagnosis.hpp"

namespace graincal::diagnosis {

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
