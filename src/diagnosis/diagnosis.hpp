#pragma once
// The diagnosis of the sim-to-real gap, engine-independent:
//   where  - residuals by segment / observable / test against the packing-noise band,
//   which  - candidate effects (and pairs) refitted from the baseline optimum and ranked by
//            AICc on an effective sample size, with held-out error,
//   how far- gap before/after, fitted extra parameters with uncertainty.
// diagnose() runs the stages of diagnosis/stages/ in order; report/diagnosis_report.hpp
// writes the result out; diagnosis/selfcheck.hpp tests it on planted effects.
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "diagnosis/decisive.hpp"
#include "diagnosis/model.hpp"
#include "diagnosis/residuals.hpp"
#include "diagnosis/settings.hpp"

namespace graincal::diagnosis {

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
  std::string label;  // the effect's name, or "a + b" for a pair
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
  bool explains = false;   // supported and closes SupportSettings::explain_threshold of the excess gap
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
  // The best candidate leaves a structured gap beyond the noise band (`after`): it explains
  // only part of the gap, and the verdict says where the rest lies.
  bool partial = false;
  std::string where_text;
  std::string verdict;
  // The candidate whose baseline parameters replaced the baseline fit (see
  // ProjectionStageSettings), and the baseline fit's own objective.
  std::string baseline_projected_from;
  double baseline_fit_objective = 0;
  // Which extra test would tell the two best models apart, when they explain the data
  // equally (DecisiveTestSettings); empty when none tie or the stage is off.
  std::optional<DecisiveTest> decisive;
  bool null_verdict() const { return !before.structured_gap; }
  const Candidate* best_candidate() const { return best ? &candidates[*best] : nullptr; }
};

// Fits the baseline parameters plus those of `effects` (starting from `start`, effect
// parameters at their absent values unless given) on the residuals selected by `keep`.
FitResult fit_model(const DiagnosisModel& model, const TestSet& measured, const std::vector<std::string>& effects,
                    const ParamValues& start, const std::function<bool(const ResidualEntry&)>& keep,
                    const DiagnosisSettings& settings);

// The misfit in excess of the packing noise, feature by feature (test x segment or
// observable): sqrt(sum over features of max(0, sum w r^2 - sum w band^2)). Feature by feature,
// because a fit selects the noise it matches: over all residuals at once, curve points below
// their band cancel an observable far outside it (docs/decisions/0002-dem-diagnosis-profile.md).
double excess_gap(const std::vector<ResidualEntry>& residuals);

// Why an effect cannot explain the flagged features (empty: it can), from its signature.
std::string signature_mismatch(const Effect& effect, const WhereAnalysis& where);

// The verdict when no candidate explains the gap: `where_text` (empty: "there is a structured
// gap"), then the supported candidate that closes the most of the excess gap, if any.
std::string unexplained_gap_verdict(const std::string& where_text, const std::vector<Candidate>& candidates);

// The parameters' one-sigma uncertainty at `fit`'s optimum, from the finite-difference
// Jacobian of its weighted residuals, inflated for their autocorrelation (n / n_eff).
std::vector<ParamEstimate> parameter_uncertainty(const DiagnosisModel& model, const TestSet& measured,
                                                 const FitResult& fit, double n_eff, const DiagnosisSettings& settings);

// The whole diagnosis. `baseline_start` are physical baseline values (the calibration's
// optimum, or a start point when settings.baseline.refit).
DiagnosisResult diagnose(const DiagnosisModel& model, const TestSet& measured, const ParamValues& baseline_start,
                         const DiagnosisSettings& settings = analytic_diagnosis_profile());

}  // namespace graincal::diagnosis
