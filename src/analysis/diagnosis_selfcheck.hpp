#pragma once
// Self-check on withheld effects: for each effect, plant it (at its realistic example value)
// in synthetic "measured" data from the model, add packing noise, diagnose with the effect
// withheld from the baseline, and score the ranking, the gap reduction and the recovery of
// the planted parameter. A null case (nothing planted) must not be flagged.
#include <string>
#include <vector>

#include "analysis/diagnosis.hpp"

namespace graincal::diagnosis {

struct SelfCheckSettings {
  DiagnosisSettings diagnosis;
  ParamValues truth;                 // baseline values of the synthetic lab
  std::vector<std::string> effects;  // empty: every registered effect the model supports
  bool include_null = true;
  unsigned noise_seed = 7;           // std::mt19937 seed; case i uses seed + i
};

struct SelfCheckCase {
  std::string planted;    // effect name, or "none"
  std::string diagnosed;  // best candidate's label, or "none"
  bool correct = false;
  double gap_reduction = 0;
  double heldout_reduction = 0;
  std::string parameter;  // the planted effect's (first) parameter
  double true_value = 0, fitted_value = 0, sigma = 0;
  bool recovered = false;  // |fitted - true| <= max(2 sigma, 5 % of the parameter's range)
  std::string verdict;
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

// Fills the diagnosed label, correctness, gap reductions and parameter recovery of a case
// from its diagnosis (spec: the planted effect's first parameter, null for the null case).
void score_case(SelfCheckCase& c, const DiagnosisResult& d, const ParamSpec* spec);

SelfCheckResult run_self_check(const DiagnosisModel& model, const SelfCheckSettings& settings);

}  // namespace graincal::diagnosis
