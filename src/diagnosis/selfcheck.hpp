#pragma once
// Self-check on withheld effects: for each effect, plant it (at its realistic example value)
// in synthetic "measured" data from the model, add packing noise, diagnose with the effect
// withheld from the baseline, and score the ranking, the gap reduction and the recovery of
// the planted parameter. A null case (nothing planted) must not be flagged. A withheld case
// (leave one effect out) plants an effect and removes it from the candidates: the verdict must
// then be an unexplained gap (a candidate named only as a partial explanation, with the share
// it closes), never another effect as the full explanation.
#include <limits>
#include <string>
#include <vector>

#include "diagnosis/diagnosis.hpp"

namespace graincal::diagnosis {

struct SelfCheckSettings {
  DiagnosisSettings diagnosis;
  ParamValues truth;                 // baseline values of the synthetic lab
  std::vector<std::string> effects;  // empty: every registered effect the model supports
  bool include_null = true;
  unsigned noise_seed = 7;           // std::mt19937 seed of the null case (case_noise_seed)
  std::vector<std::string> withheld;  // effects planted and withheld from the candidates
};

struct SelfCheckCase {
  std::string planted;    // effect name, or "none"
  bool withheld = false;  // the planted effect was no candidate: correct is "unexplained gap"
  std::string diagnosed;  // best candidate's label, "none" (nothing flagged) or "unexplained gap"
  bool partial = false;   // the best candidate leaves a structured gap (DiagnosisResult::partial)
  bool correct = false;
  double gap_reduction = 0;
  double heldout_reduction = 0;
  std::string parameter;  // the planted effect's (first) parameter
  double true_value = 0, fitted_value = 0, sigma = 0;
  bool recovered = false;  // |fitted - true| <= max(2 sigma, 5 % of the parameter's range)
  std::string verdict;
  // The objective of the baseline fit, of the planted effect's own refit (NaN when it was
  // not fitted) and of the planted model at the planted values themselves, and the total gap
  // reduction the truth would give, 1 - sqrt(truth / baseline): with the packing noise in
  // the data even the truth leaves a gap, and a refit ending above the truth is a search
  // failure, not a blind spot of the data.
  double baseline_objective = 0;
  double planted_fit_objective = std::numeric_limits<double>::quiet_NaN();
  double truth_objective = std::numeric_limits<double>::quiet_NaN();
  double truth_reduction = std::numeric_limits<double>::quiet_NaN();
  double excess_reduction = 0;  // the best candidate's, on the gap beyond the noise band
  // Where the diagnosis started: empty for the truth, else the lab's own fit ("G=..., mu_s=...").
  std::string started_from;
  // The lab's own measurement that corrected the planted effect ("blank test"), empty if none.
  std::string corrected_by;
};

struct SelfCheckResult {
  std::vector<SelfCheckCase> cases;
  std::size_t correct() const;
  std::string confusion_table() const;  // Markdown: planted (rows) vs diagnosed (columns)
  std::string summary_table() const;    // Markdown: one row per case
};

// Synthetic measured data: the model's prediction with `effects` at `values`, plus white
// Gaussian noise of the model's seed-scatter standard deviation on every curve point and
// observable. The measurement itself carries no band (the prediction's band covers it).
TestSet synthetic_measurement(const DiagnosisModel& model, const ParamValues& values,
                              const std::vector<std::string>& effects, unsigned seed);

// The cases of a self-check: "none" (when include_null), then `effects`, or every registered
// effect the model supports when `effects` is empty.
std::vector<std::string> planted_cases(const DiagnosisModel& model, const std::vector<std::string>& effects,
                                       bool include_null);

// A case to run: its planted effect ("none") and whether it is withheld from the candidates.
struct PlannedCase {
  std::string planted;
  bool withheld = false;
};
// planted_cases(), then each of `withheld` planted and withheld; with `withheld` and no
// `effects`, only the null case (if included) and the withheld ones.
std::vector<PlannedCase> self_check_plan(const DiagnosisModel& model, const std::vector<std::string>& effects,
                                         bool include_null, const std::vector<std::string>& withheld);
// The case's name in tables and folders: the planted effect, "<effect> withheld" for a withheld one.
std::string case_label(const std::string& planted, bool withheld);
// The diagnosis settings of a case: `base`, and for a withheld case its planted effect no candidate.
DiagnosisSettings case_settings(const DiagnosisSettings& base, const PlannedCase& c);

// The noise seed of a planted case: `base` for the null case, base + 1 + the effect's place in
// the registry otherwise, so that a case's synthetic data do not depend on which other cases
// run with it.
unsigned case_noise_seed(unsigned base, const std::string& planted);

// Fills the diagnosed label, correctness, gap reductions and parameter recovery of a case
// from its diagnosis (spec: the planted effect's first parameter, null for the null case).
void score_case(SelfCheckCase& c, const DiagnosisResult& d, const ParamSpec* spec);
// A case whose planted effect the lab's own measurement corrected (the blank test's frame
// subtracted): correct when the diagnosis flags nothing; `measured` is that measurement's value
// of the planted parameter, recovered within `relative_tolerance` of the planted one.
void score_corrected_case(SelfCheckCase& c, const std::string& corrected_by, double measured, double relative_tolerance);
// Whether a fitted extra parameter recovered the planted value: within 2 sigma or 5 % of its
// range, a log-scale one in ln(value) against its log range (on the linear range of the
// wall-friction ratio, 0.25-4, the LIGGGHTS fit 0.32 +- 0.03 "recovered" 0.45).
bool parameter_recovered(const ParamSpec& spec, double fitted, double sigma, double truth);

// Fills the case's objectives at the truth (`truth`: baseline and planted values; `effects`:
// the planted one, or none) and of the planted effect's refit. One prediction.
void score_truth(SelfCheckCase& c, const DiagnosisResult& d, const DiagnosisModel& model, const TestSet& measured,
                 const ParamValues& truth, const std::vector<std::string>& effects);

SelfCheckResult run_self_check(const DiagnosisModel& model, const SelfCheckSettings& settings);

}  // namespace graincal::diagnosis
