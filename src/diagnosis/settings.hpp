#pragma once
// The diagnosis's settings, one group per stage (diagnosis/stages/), and its two named
// profiles: the analytic one (a smooth, cheap model: the defaults) and the DEM one (a chaotic,
// costly engine: a small budget and the controls that noise needs). Measured reasons for the
// DEM choices: docs/decisions/0002-dem-diagnosis-profile.md.
#include <cstddef>
#include <limits>
#include <map>
#include <set>
#include <string>

#include "diagnosis/residuals.hpp"
#include "numerics/optimizer.hpp"

namespace graincal::diagnosis {

class DiagnosisObserver;

// none: no held-out fits (for engines too slow for them); candidates are then judged by
// AICc alone and the held-out figures are NaN.
enum class HoldoutMode { automatic, by_test, by_branch, none };

struct BaselineStageSettings {
  bool refit = true;        // false: the start values already are the baseline optimum
  int max_evaluations = 0;  // the refit's budget (0: the optimizer's)
};

struct CandidateStageSettings {
  bool prune_by_signature = true;  // skip an effect whose signature cannot move the flagged features
  bool fit_without_gap = false;    // fit candidates even on a null verdict
  // A refit whose effect changes the packing (Effect::changes_packing) starts its parameter at
  // the best of this many evenly spaced values, (i - 1/2) / n of the unit range, and the
  // absent value, the baseline parameters held (0: start at the absent value).
  int scan_points = 0;
  bool scan_every_effect = false;  // ...the same scan for every effect
  // Each scan point is tried again after one Gauss-Newton step in the baseline parameters,
  // with their Jacobian at the start (forward differences of DiagnosisSettings::jacobian_step,
  // the effect absent), so that an effect is not judged against a baseline tuned without it.
  bool scan_steps_baseline = false;
  // Effects that are no candidate for this job, each with the reason the report gives: the
  // data are corrected for them (Effect::corrected_in), or the job's tests cannot run them
  // (Effect::cannot_run).
  std::map<std::string, std::string> not_candidates;
  // Those of not_candidates the measurements are already corrected for (a blank test's frame
  // travel subtracted), as against withheld or not runnable.
  std::set<std::string> corrected;
};

// After the single candidates, the baseline model at each candidate's baseline parameters
// (its effect dropped; one prediction each): one that scores below the baseline fit becomes
// the baseline, and every gap is measured from it.
struct ProjectionStageSettings {
  bool project = false;
  bool refit_from_projected = false;  // ...and the candidates that did not beat it are refitted from it
};

// The best `count` single candidates (by objective, those below the baseline) get a second
// descent of `evaluations` predictions from their optimum (0: none).
struct PolishStageSettings {
  std::size_t count = 0;
  int evaluations = 0;
};

struct PairStageSettings {
  double threshold = 0.7;  // try pairs when no single closes this much of the excess gap
  std::size_t pool = 3;    // pairs among the best this many singles
};

struct SupportSettings {
  // An effect is supported when it lowers AICc by more than this against the baseline
  // (Burnham & Anderson 2002, Model Selection, sec. 2.6: Delta > 2 is substantial support).
  double min_aicc_improvement = 2.0;
  // A supported candidate "explains" the gap when it also closes at least this fraction of
  // the gap in excess of the packing noise; below it, it only helps.
  double explain_threshold = 0.5;
  // The best candidate explains only part of the gap when at least this many features stay
  // flagged beyond the band after it. One is the false alarm any noise draw risks at the
  // family's level (on the analytic fake one of 18 planted-effect fits, noise seed 21, left
  // its unloading tail flagged at band p 0.01, as the truth itself would); the stand-ins for a
  // withheld effect there left nine.
  std::size_t partial_min_flagged = 2;
};

// A candidate that refills the bed (DiagnosisModel::refills) is supported only if its
// objective beats the best the baseline scores on the model's other beds at the candidate's
// own baseline parameters (DiagnosisModel::packing_lottery), and if the best of as many new
// fills as its fit drew would score that low with chance below `alpha` (lottery_p_value).
struct LotteryStageSettings {
  bool enabled = true;
  double alpha = 0.05;
};

struct HoldoutStageSettings {
  HoldoutMode mode = HoldoutMode::automatic;  // automatic: by test when >= 2 tests
  // Held-out fits for at most this many candidates (0: every fitted one): those that explain
  // the gap on the fitting data, in AICc order, until one also holds on the held-out data.
  std::size_t leaders = 0;
  // Whether a candidate that raises the held-out error loses its support (false: the held-out
  // figures are reported, and stated in the verdict, but do not decide).
  bool vetoes = true;
};

// When two models (the baseline and the fitted candidates that keep their packing-lottery
// standing) explain the data equally, the extra measurement that would tell them apart
// (diagnosis/decisive.hpp).
struct DecisiveTestSettings {
  bool enabled = true;
  // Two models explain the data equally when their AICc differ by at most this (Burnham &
  // Anderson 2002, sec. 2.6: models within 2 of the best have substantial support).
  double aicc_tie = 2.0;
  // An extra test decides when the two models' predictions differ by at least this many of
  // its noise bands (one lab specimen; 2: the two-sided 95 % level, 1.96, rounded up).
  double min_separation = 2.0;
  bool simulate_variants = true;  // also predict the model's variant tests (a second diameter, a second bed height)
};

struct DiagnosisSettings {
  SegmentSettings segments;
  // Tight tolerances: the fit must reach the noise floor, or misfit left by the optimizer
  // would read as an unexplained gap.
  OptimizerSettings optimizer{.algorithm = "bobyqa", .max_evaluations = 1500, .relative_x_tolerance = 1e-7,
                              .relative_f_tolerance = 1e-9};
  double jacobian_step = 1e-4;  // finite-difference step on the unit box
  BaselineStageSettings baseline;
  CandidateStageSettings candidates;
  ProjectionStageSettings projection;
  PolishStageSettings polish;
  PairStageSettings pairs;
  SupportSettings support;
  LotteryStageSettings lottery;
  HoldoutStageSettings holdout;
  DecisiveTestSettings decisive;
  // Told of every step (diagnosis/observer.hpp); null: silent.
  DiagnosisObserver* observer = nullptr;
};

// A smooth analytic model: every fit runs to the noise floor with BOBYQA (the defaults).
DiagnosisSettings analytic_diagnosis_profile();

// A DEM engine: every candidate fit gets `evaluations` predictions of least squares (LM,
// noise-robust: numerics/least_squares.hpp) from the baseline optimum, after a scan of its
// parameter with a Gauss-Newton step of the baseline parameters at every scan point; the
// baseline refit gets twice that; finite-difference steps of 5 % of the unit box (well above
// the ~1-2 % chaos of DEM curves); every supported candidate fitted (no pruning by
// signature); the candidates projected on the baseline; a second descent for the two best;
// at most one pair; held-out fits for the two leading candidates, reported, not deciding;
// observables weighed by their measured noise band, up to their test's whole curve.
DiagnosisSettings dem_diagnosis_profile(int evaluations);

}  // namespace graincal::diagnosis
