#pragma once
// DiagnosisModel: what the diagnosis needs from a simulator. The engine-backed model
// (study/engine_diagnosis_model.hpp) and the tests' analytic fake (tests/support/) implement it.
#include <string>
#include <vector>

#include "diagnosis/curves.hpp"
#include "diagnosis/parameters.hpp"
#include "diagnosis/effects/effect.hpp"

namespace graincal::diagnosis {

// A test the lab has not run, as a model can predict it: the job's first test in a cylinder
// of diameter_factor times the diameter, with a bed of bed_height_factor times the height;
// the forces scale with the piston area (the same stresses) and a weighed sample's mass with
// the bed's volume. (A lot's specimens share one set-up: the first stands for them all.)
struct TestVariant {
  std::string name;         // what a lab would call it, e.g. "second diameter (200 mm)"
  double diameter_factor = 1;
  double bed_height_factor = 1;
};

class DiagnosisModel {
 public:
  virtual ~DiagnosisModel() = default;
  virtual std::string name() const = 0;
  // The baseline parameters (e.g. G, mu_s, c_r, mu_r), bounds and scales.
  virtual std::vector<ParamSpec> baseline_parameters() const = 0;
  // A starting point for the baseline fit (physical values of the baseline parameters).
  virtual ParamValues nominal() const = 0;
  // Whether predict() implements this (non-exact) effect.
  virtual bool implements(const std::string& effect_name) const = 0;
  // Predicted curves for every test, on the model's force grids, with the seed-scatter band.
  // `values` holds the baseline parameters and the parameters of `active_effects` (only
  // effects this model implements are passed).
  virtual TestSet predict(const ParamValues& values, const std::vector<std::string>& active_effects) const = 0;
  // Optional: start the simulations of several later predict() calls at once (a DEM model
  // runs them in parallel and caches them); the default does nothing.
  virtual void prefetch(const std::vector<ParamValues>& /*values*/, const std::vector<std::string>& /*active_effects*/) const {}
  // Optional: the baseline model at `values` on beds other than its own (a DEM noise probe's
  // beds), one TestSet per bed. A candidate that refills the bed is supported only if it beats
  // the best of them at its own baseline parameters (Candidate::lottery_best). Default: none.
  virtual std::vector<TestSet> packing_lottery(const ParamValues& /*values*/) const { return {}; }
  // Whether every value of the effect's parameter means a new fill. Default:
  // Effect::changes_packing.
  virtual bool refills(const std::string& effect_name) const;
  // The variant tests this model can predict (the decisive-test stage). Default: none.
  virtual std::vector<TestVariant> test_variants() const { return {}; }
  // A variant's predicted tests, as predict() gives the job's. Default: throws ConfigError.
  virtual TestSet predict_variant(const TestVariant& variant, const ParamValues& values,
                                  const std::vector<std::string>& active_effects) const;
};

// Whether the diagnosis can try the effect with this model (exact, or implemented).
bool supports(const DiagnosisModel& model, const Effect& effect);

// Prediction with effects: model-implemented ones go to the model, exact ones
// (Effect::exact) transform its output.
TestSet predict_with_effects(const DiagnosisModel& model, const ParamValues& values,
                             const std::vector<std::string>& effect_names);
// The same for a variant test (DiagnosisModel::predict_variant).
TestSet predict_variant_with_effects(const DiagnosisModel& model, const TestVariant& variant, const ParamValues& values,
                                     const std::vector<std::string>& effect_names);
// model.prefetch for the model-implemented effects among effect_names.
void prefetch_with_effects(const DiagnosisModel& model, const std::vector<ParamValues>& values,
                           const std::vector<std::string>& effect_names);

}  // namespace graincal::diagnosis
