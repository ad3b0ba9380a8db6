#pragma once
// The diagnosis as stages, run in this order by diagnose() (diagnosis/diagnosis.cpp) over one
// DiagnosisState. Each stage is one function in a file of this folder; a stage that reaches a
// verdict sets DiagnosisState::finished and the later ones do not run.
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "diagnosis/diagnosis.hpp"

namespace graincal::diagnosis {

using Keep = std::function<bool(const ResidualEntry&)>;
inline const Keep kAllResiduals = [](const ResidualEntry&) { return true; };

// RMS of the weighted residuals `keep` selects (0 when none).
double rms_gap(const std::vector<ResidualEntry>& residuals, const Keep& keep);
std::size_t count_residuals(const std::vector<ResidualEntry>& residuals, const Keep& keep);
// 1 - after / before; NaN when either is unknown (no hold-out).
double reduction(double before, double after);
// The residuals of `model` with `effects` at physical `values` against `measured`.
std::vector<ResidualEntry> residuals_at(const DiagnosisModel& model, const TestSet& measured,
                                        const std::vector<std::string>& effects, const ParamValues& values,
                                        const SegmentSettings& segments);

// What the stages share: the inputs, the result being built, the candidates so far and the
// progress counters.
struct DiagnosisState {
  DiagnosisState(const DiagnosisModel& m, const TestSet& t, const DiagnosisSettings& s);

  const DiagnosisModel& model;
  const TestSet& measured;
  const DiagnosisSettings& settings;
  DiagnosisResult result;
  std::vector<Candidate> fitted;   // fitted candidates (singles, then pairs)
  std::vector<Candidate> skipped;  // candidates not fitted, with the reason
  double excess_before = 0;        // the baseline's gap beyond the noise band
  bool finished = false;

  // Progress: fits finished and planned, the best objective so far.
  std::chrono::steady_clock::time_point started;
  std::size_t fits_done = 0, fits_planned = 0;
  double best_objective = 0;
  std::string best_label = "baseline";

  // The baseline's gap: where it lies, its RMS and the plain-language where.
  void locate_baseline_gap();
  // A candidate's gap reductions against the current baseline.
  void score(Candidate& c) const;
  // Fits `c` from `start` (its effects' parameters absent unless given), then finish_fit.
  void fit_candidate(Candidate& c, const ParamValues& start);
  // Marks `c` fitted, scores it and reports the fit.
  void finish_fit(Candidate& c);
};

// Stage 1: the baseline fit (or the given optimum) and where its gap lies; a null verdict
// ends the diagnosis unless candidates are fitted without a gap.
void fit_baseline(DiagnosisState& state, const ParamValues& start);
// Stage 2: every registered effect the model supports, refitted from the baseline optimum.
void fit_single_candidates(DiagnosisState& state);
// Stage 3: the baseline model at each candidate's baseline parameters (ProjectionStageSettings).
void project_candidates_on_baseline(DiagnosisState& state);
// Stage 4: a second descent for the leading candidates (PolishStageSettings).
void polish_leaders(DiagnosisState& state);
// Stage 5: pairs of the best singles when none closes enough of the gap (PairStageSettings).
void fit_pairs(DiagnosisState& state);
// Stage 6: AICc and BIC on one effective sample size; support; candidates ranked by AICc.
void rank_by_information_criteria(DiagnosisState& state);
// Stage 7: the packing lottery for the supported candidates that refill the bed.
void play_packing_lottery(DiagnosisState& state);
// Stage 8: held-out fits (HoldoutStageSettings).
void check_holdout(DiagnosisState& state);
// Stage 9: which candidate explains the gap, its parameters and the verdict.
void reach_verdict(DiagnosisState& state);
// Stage 10, after the verdict: when the two best models explain the data equally, the extra
// test that would tell them apart (DecisiveTestSettings).
void suggest_decisive_test(DiagnosisState& state);

// "<subject> lies mainly in <region> (..); furthest off: .." for a flagged gap, else "".
std::string describe_where(const WhereAnalysis& where, const std::string& subject);

// The null verdict's text.
extern const char* const kNullVerdict;

}  // namespace graincal::diagnosis
