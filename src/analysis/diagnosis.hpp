#pragma once
// The diagnosis of the sim-to-real gap, engine-independent:
//   where  - residuals by segment / observable / test against the packing-noise band,
//   which  - candidate effects (and pairs) refitted from the baseline optimum and ranked by
//            AICc on an effective sample size, with held-out error,
//   how far- gap before/after, fitted extra parameters with uncertainty.
// diagnosis_report.hpp writes it out; diagnosis_selfcheck.hpp tests it on planted effects.
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "analysis/diagnosis_model.hpp"
#include "analysis/diagnosis_residuals.hpp"
#include "fit/optimizer.hpp"

namespace graincal::diagnosis {

// none: no held-out fits (for engines too slow for them); candidates are then judged by
// AICc alone and the held-out figures are NaN.
enum class HoldoutMode { automatic, by_test, by_branch, none };

struct DiagnosisSettings {
  SegmentSettings segments;
  // Tight tolerances: the fit must reach the noise floor, or misfit left by the optimizer
  // would read as an unexplained gap (the looser defaults of the DEM calibration stop early).
  OptimizerSettings optimizer{.algorithm = "bobyqa", .max_evaluations = 1500, .relative_x_tolerance = 1e-7,
                              .relative_f_tolerance = 1e-9};
  bool refit_baseline = true;        // false: the start values already are the baseline optimum
  bool prune_by_signature = true;
  bool fit_candidates_without_gap = false;  // fit candidates even on a null verdict
  double pair_threshold = 0.7;       // try pairs when no single closes this much of the excess gap
  std::size_t pair_pool = 3;         // pairs among the best this many singles
  // An effect is supported when it lowers AICc by more than this against the baseline
  // (Burnham & Anderson 2002, Model Selection, sec. 2.6: Delta > 2 is substantial support)
  // and does not raise the held-out error.
  double min_aicc_improvement = 2.0;
  // A candidate whose effect refills the bed (DiagnosisModel::refills: shape, size spread)
  // draws a new packing with every value it tries, and on a lab bed the model never filled one
  // of them matches the lab's fill better by chance: on the unseen-packing LIGGGHTS example
  // polydispersity "explained" a wall-friction lab by 71 %. Such a candidate is supported only
  // if its objective beats the best the baseline scores on any of the model's other beds
  // at the candidate's own baseline parameters (DiagnosisModel::packing_lottery: the noise
  // probe's beds, one more run each), and if the best of as many new fills as its fit drew
  // (its predictions) would score that low with chance below lottery_alpha
  // (lottery_p_value). Beating the best of 12 beds alone let polydispersity through: 0.052
  // against 0.108, after its fit drew ~30 fills. false: no such control.
  bool packing_lottery = true;
  double lottery_alpha = 0.05;
  // A supported candidate "explains" the gap when it also closes at least this fraction of
  // the gap in excess of the packing noise; below it, it only helps.
  double explain_threshold = 0.5;
  HoldoutMode holdout = HoldoutMode::automatic;  // automatic: by test when >= 2 tests
  // Held-out fits for at most this many candidates (0: every fitted one): those that explain
  // the gap on the fitting data, in AICc order, until one also holds on the held-out data. A
  // DEM fold fit costs a candidate fit; the rest keep NaN held-out figures.
  std::size_t holdout_leaders = 0;
  // Whether a candidate that raises the held-out error loses its support. false: the held-out
  // figures are reported (and stated in the verdict) but do not decide.
  bool holdout_vetoes = true;
  double jacobian_step = 1e-4;       // finite-difference step on the unit box
  // A refit with an effect that changes the packing (particle shape, polydispersity) starts
  // its parameter at the best of this many evenly spaced values, (i - 1/2) / n of the unit
  // range, and the absent value, the baseline parameters held: from the absent value
  // (spheres) a difference step compares two unrelated packings and LM stalled there (0 %
  // gap reduction, LIGGGHTS self-check). 0: start at the absent value.
  int packing_effect_scan_points = 0;
  // The same scan for every effect: on a DEM objective a short LM from the absent value can
  // fail to leave it (the LIGGGHTS wall-friction refit ended where it started, 12 of 12
  // evaluations spent, while the planted ratio halved the wall friction).
  bool scan_every_effect = false;
  // Each scan point is tried a second time after one Gauss-Newton step in the baseline
  // parameters, with their Jacobian at the start (forward differences of jacobian_step,
  // the effect absent): an effect moves the curve, and the baseline parameters held at the
  // baseline optimum compensate for its absence, so a scan that holds them compares the
  // effect against a baseline tuned to do without it (every clump of the LIGGGHTS shape
  // scan lost to the sphere at the sphere's G).
  bool scan_steps_baseline = false;
  // The baseline refit's budget (0: the optimizer's): a baseline left above its optimum
  // credits every candidate with the baseline's own unfinished descent.
  int baseline_max_evaluations = 0;
  // After the single candidates, the baseline model is evaluated at each candidate's
  // baseline parameters (its effect dropped; one prediction each). If one scores below the
  // baseline fit, that point becomes the baseline and every gap is measured from it: in the
  // LIGGGHTS shape case a 12-evaluation baseline stopped at G = 23 MPa, and machine
  // compliance "closed 76 %" with its compliance at 0 and G at 16 MPa.
  bool project_candidates_on_baseline = false;
  // ...and then every candidate that did not beat the new baseline is fitted again from it.
  bool refit_from_projected_baseline = false;
  // The best `leader_polish_count` single candidates (by objective, those below the baseline)
  // get a second descent of `leader_polish_evaluations` predictions from their optimum: a
  // short DEM budget stops on a curved valley (the LIGGGHTS wall-friction refit spent its 12
  // at ratio 0.72, G 9.4 MPa, mu_s 0.46 against the planted 0.45, 11 MPa, 0.6), and the
  // ranking and the gap reduction are read off the leaders. 0: no second descent.
  std::size_t leader_polish_count = 0;
  int leader_polish_evaluations = 0;
  // One line per finished step (baseline, each candidate fit, with the best so far and the
  // time left at the pace so far); empty: silent.
  std::function<void(const std::string&)> progress;
};

struct FitResult {
  std::vector<std::string> effects;
  std::vector<ParamSpec> free_parameters;  // baseline then effect parameters
  std::vector<double> unit_x;
  ParamValues values;
  double objective = 0;  // over the fitting residuals
  int evaluations = 0;
  std::vector<ResidualEntry> residuals;  // all residuals at the optimum (fitted and held out)
};

struct ParamEstimate {
  std::string name;
  std::string unit;
  double value = 0;
  double sigma = 0;  // one standard deviation, from the finite-difference Jacobian
};

struct Candidate {
  std::string label;  // "contact_plasticity" or "a + b"
  std::vector<std::string> effects;
  bool fitted = false;
  std::string skip_reason;  // why not fitted (pruned by signature, not implemented)
  FitResult fit;
  std::size_t k = 0;            // fitted parameters
  double gap_after = 0;         // RMS of the weighted fitting residuals
  double reduction = 0;         // 1 - gap_after / gap_before
  double excess_reduction = 0;  // the same on the gap in excess of the noise band
  double aicc = 0, bic = 0, delta_aicc = 0, delta_bic = 0;  // deltas against the baseline
  double heldout_after = 0;     // RMS on held-out data
  double heldout_reduction = 0;
  bool supported = false;  // lowers AICc enough without raising the held-out error (and
                           // beats the packing lottery if it refills the bed)
  bool refills = false;        // one of its effects refills the bed (DiagnosisModel::refills)
  bool beats_lottery = true;   // refills: its objective is below lottery_best
  // The best objective of the baseline model, at this candidate's baseline parameters, on the
  // packing lottery's beds (NaN: not drawn), and how many beds.
  double lottery_best = std::numeric_limits<double>::quiet_NaN();
  std::size_t lottery_beds = 0;
  double lottery_p = std::numeric_limits<double>::quiet_NaN();  // lottery_p_value, draws = its predictions
  bool explains = false;   // supported and closes explain_threshold of the excess gap
  std::map<std::string, double> feature_z_rms;  // pooled rms(residual / band) per feature
  std::vector<ParamEstimate> extra_parameters;  // the effects' parameters (best candidate)
};

struct DiagnosisResult {
  std::string model_name;
  SegmentSettings segments;
  FitResult baseline;
  WhereAnalysis before;
  double gap_before = 0;
  double heldout_before = 0;
  double baseline_aicc = 0, baseline_bic = 0;
  double n = 0, rho1 = 0, n_eff = 0;  // for the information criteria (shared by all models)
  std::string holdout_description;
  std::vector<Candidate> candidates;  // fitted ones ranked by AICc, then those skipped
  std::optional<std::size_t> best;    // index of the best (lowest AICc) candidate that explains
  WhereAnalysis after;                // residuals of the best candidate
  std::string where_text;
  std::string verdict;
  // The candidate whose baseline parameters replaced the baseline fit (see
  // DiagnosisSettings::project_candidates_on_baseline), and the baseline fit's own objective.
  std::string baseline_projected_from;
  double baseline_fit_objective = 0;
  bool null_verdict() const { return !before.structured_gap; }
  const Candidate* best_candidate() const { return best ? &candidates[*best] : nullptr; }
};

// Fits the baseline parameters plus those of `effects` (starting from `start`, effect
// parameters at their absent values unless given) on the residuals selected by `keep`.
FitResult fit_model(const DiagnosisModel& model, const TestSet& measured, const std::vector<std::string>& effects,
                    const ParamValues& start, const std::function<bool(const ResidualEntry&)>& keep,
                    const DiagnosisSettings& settings);

// The misfit in excess of the packing noise, feature by feature (test x segment or
// observable): sqrt(sum over features of max(0, sum w r^2 - sum w band^2)). Taken over all
// residuals at once, a baseline whose curve points sit below their band (a fit selects the
// noise it matches) cancelled a base share 6 bands off: the LIGGGHTS wall-friction case had
// no excess to close.
double excess_gap(const std::vector<ResidualEntry>& residuals);

// Why an effect cannot explain the flagged features (empty: it can), from its signature.
std::string signature_mismatch(const Effect& effect, const WhereAnalysis& where);

// The verdict when no candidate explains the gap: `where_text` (empty: "there is a structured
// gap"), then the supported candidate that closes the most of the excess gap, if any.
std::string unexplained_gap_verdict(const std::string& where_text, const std::vector<Candidate>& candidates);

// The whole diagnosis. `baseline_start` are physical baseline values (the calibration's
// optimum, or a start point when settings.refit_baseline).
DiagnosisResult diagnose(const DiagnosisModel& model, const TestSet& measured, const ParamValues& baseline_start,
                         const DiagnosisSettings& settings = {});

}  // namespace graincal::diagnosis
