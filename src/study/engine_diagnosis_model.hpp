#pragma once
// The engine-backed DiagnosisModel: a calibration job's free parameters are the baseline,
// effects change the Scenario, and every prediction runs the job's tests over its packing
// seeds through FitProblem and the job's Evaluator (so the cache, resume and parallel runs
// are the calibration's). Each test's prediction is the mean over the seeds on the
// diagnosis force grids; the seed scatter is the band.
//
// An effect changes the replicate scenarios (Effect::apply) where the engine supports what it
// needs (Effect::required_capabilities, Engine::supports); an exact one is applied to the
// predictions by the diagnosis layer (diagnosis/model.hpp).
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "diagnosis/model.hpp"
#include "core/job.hpp"
#include "evaluate/evaluator.hpp"

namespace graincal::diagnosis {

struct EngineModelSettings {
  std::size_t loading_points = 20;    // force-grid points per branch (diagnosis residuals)
  std::size_t unloading_points = 15;
  // With fewer than two packing seeds there is no seed scatter: the band is this fraction of
  // the peak displacement (and of each observable). 1.5 %: three LIGGGHTS fills of the 100 mm
  // bed scattered by about 1.5 % in peak displacement.
  double single_seed_band_fraction = 0.015;
  // With 2-3 seeds the point-wise standard deviation is itself uncertain by ~50 %; it is
  // floored at this fraction of the branch's pooled (RMS) scatter so that no point gets a
  // near-zero band by chance.
  double band_floor_of_pooled = 0.5;
};

// Changes `s` for the active effects at `values` (each Effect::apply, the values rounded as
// every value that reaches a scenario is). Throws ConfigError for a value it cannot realise.
void apply_effects(Scenario& s, const ParamValues& values, const std::vector<std::string>& active_effects);

// The job's measured curves on the force grids of the diagnosis.
TestSet measured_test_set(const CalibrationJob& job, const EngineModelSettings& settings = {});

class EngineDiagnosisModel final : public DiagnosisModel {
 public:
  // job and evaluator must outlive the model; job.engine names the engine behind evaluator.
  EngineDiagnosisModel(const CalibrationJob& job, Evaluator& evaluator, EngineModelSettings settings = {});

  std::string name() const override;
  std::vector<ParamSpec> baseline_parameters() const override;
  ParamValues nominal() const override;
  bool implements(const std::string& effect_name) const override;
  TestSet predict(const ParamValues& values, const std::vector<std::string>& active_effects) const override;
  // Runs every replicate of these predictions in one parallel batch (then cached).
  void prefetch(const std::vector<ParamValues>& values, const std::vector<std::string>& active_effects) const override;

  // The replicate scenarios a prediction runs ([test][seed]), for tests and reports.
  std::vector<std::vector<Scenario>> scenarios(const ParamValues& values,
                                               const std::vector<std::string>& active_effects) const;
  int predictions() const { return predictions_; }
  int failed_predictions() const { return failed_; }

  // Where the probe's replicates differ: in their packing (the job's seeds and new ones, one
  // run each: the scatter of a lab curve from a bed the model never filled, the real case),
  // or only by a perturbation of the job's own packings (the scatter of a lab that shares the
  // model's packing, as the self-check's does).
  enum class NoiseSource { packings, perturbations };
  // Measures the packing-noise band once, at `values` without effects, from `replicates`
  // runs per test (distinct beds only; the first are the predictions' own, so cached), and
  // from then on gives every prediction that band: each grid point's scatter as a fraction
  // of the peak displacement, each observable's as a fraction of its value, with
  // (distinct runs - 1) degrees of freedom (TestCurves::scatter_dof). Without it, each
  // prediction's band is the scatter of its own few replicates: with two, one degree of
  // freedom, and the same observable's band differed 13-fold between two LIGGGHTS self-check
  // cases.
  void measure_noise(const ParamValues& values, int replicates, NoiseSource source = NoiseSource::packings);
  double noise_dof(std::size_t test) const { return test < noise_.size() ? noise_[test].dof : 0.0; }
  // The noise probe's distinct beds, one run per test each, at `values` with the measured
  // band (empty before measure_noise; the probe's own values come from the cache).
  std::vector<TestSet> packing_lottery(const ParamValues& values) const override;
  // Whether the effect refills the bed of any of the job's tests (Effect::refills).
  bool refills(const std::string& effect_name) const override;
  // The other of the 100 and 200 mm cylinders at the same bed height, and half the bed in
  // the same cylinder. Their bands are their own replicates' scatter, floored at the
  // measured noise of the job's test (measure_noise).
  std::vector<TestVariant> test_variants() const override;
  TestSet predict_variant(const TestVariant& variant, const ParamValues& values,
                          const std::vector<std::string>& active_effects) const override;

 private:
  struct NoiseModel {
    std::vector<double> loading_fraction, unloading_fraction;  // of the peak displacement
    std::map<std::string, double> observable_fraction;         // of the observable's value
    double dof = 0;                                            // 0: not measured
    double lag1_correlation = 0;                               // along a branch
  };
  void apply_noise_model(TestCurves& curves, std::size_t test) const;
  // The replicates' mean on the diagnosis grids with their scatter as the band (a bed
  // compressed to nothing, counted as failed, when there are none).
  TestCurves mean_of_replicates(const std::string& name, const Scenario& s, const std::vector<TestCurves>& reps) const;
  // The job's free parameters at `values` (the start where a value is missing), rounded.
  static std::vector<double> physical_values(const CalibrationJob& job, const ParamValues& values);
  std::vector<std::vector<TestCurves>> replicate_curves(const CalibrationJob& job, const ParamValues& values,
                                                        const std::vector<std::string>& active_effects) const;

  const CalibrationJob& job_;
  Evaluator& evaluator_;
  EngineModelSettings settings_;
  std::vector<NoiseModel> noise_;
  std::optional<CalibrationJob> probe_;  // the noise probe's job: its beds are the lottery's
  mutable int predictions_ = 0, failed_ = 0;
};

}  // namespace graincal::diagnosis
