#pragma once
// `calib diagnose` as a library: the diagnosis of a calibration job on its engine, and the
// self-check on synthetic measurements made by the synth machinery (laboratory_curve +
// add_instron_noise, written as labelled Instron CSVs and read back).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "diagnosis/selfcheck.hpp"
#include "study/engine_diagnosis_model.hpp"

namespace graincal::diagnosis {

// Replicates of the noise probe that measures the packing-noise band once per diagnosis (11
// degrees of freedom: a standard deviation known to about +-21 %; on the 60 mm LIGGGHTS bed
// 10 runs more than the first prediction, ~30 s on 2 cores).
inline constexpr int kNoiseProbeReplicates = 12;

// The baseline: the fit's result.json ("parameters": [{name, value}]) when `result_json`
// exists, else empty.
ParamValues read_baseline(const std::filesystem::path& result_json);

struct EngineSelfCheckSettings {
  DiagnosisSettings diagnosis = dem_diagnosis_profile(8);
  std::vector<std::string> effects;  // empty: every effect the model supports
  bool include_null = true;
  std::vector<std::string> withheld;  // effects planted and withheld from the candidates (SelfCheckSettings)
  // Packing seed of the synthetic lab (+ test index), or, equal to the job's only packing seed,
  // the model's own fill for every test (the lab then differs by chaos alone).
  std::uint32_t synthetic_seed = 9001;
  std::uint32_t noise_seed = 7;         // of the null case; see case_noise_seed
  std::string command;                  // the command line, written into every synthetic CSV
  // Planted values instead of the effects' examples (which are sized for the 100 mm, 785 N
  // test: 4e-7 m/N of compliance is 1.7 % of the CI-scale peak displacement, inside the
  // packing noise).
  ParamValues planted_values;
  // The synthetic lab also reads K on an instrumented side wall and the base/piston force
  // ratio on a base load cell (noise-free, as `calib synth` writes them), and the diagnosis
  // compares them; off: the piston curve only.
  bool measure_wall_forces = false;
  // A case whose lab's frame has a compliance also records a blank run of it (blank.csv in the
  // case's folder), fitted and subtracted from the lab's tests as [apparatus] blank_test does;
  // the effects it corrects are no candidates, and the case is scored by score_corrected_case.
  bool blank_test = false;
  // Perturbed replicates of the noise probe at the baseline start (EngineDiagnosisModel::
  // measure_noise); 0: each prediction's own replicates give its band.
  int noise_probe_replicates = kNoiseProbeReplicates;
  // Writes a case's report into the folder given (report/diagnosis_report.hpp write_report);
  // empty: no per-case report.
  std::function<void(const DiagnosisResult&, const std::filesystem::path&)> write_case_report;
  // Fits the baseline parameters to a case's synthetic lab, as `calib fit` does a user's (the
  // lab job's run_dir is the case's own folder); the case's noise probe and diagnosis then
  // start from that fit. Empty: they start from the truth.
  std::function<ParamValues(const CalibrationJob& lab)> fit_lab;
};

// Makes each effect that the tests' own measurements correct (a blank test's frame travel
// subtracted) no candidate, with the reason, unless it is no candidate already.
void exclude_corrected_effects(const std::vector<TestCase>& tests, CandidateStageSettings& candidates);

// For each planted effect (at its example value, on top of `truth`), makes a synthetic
// measured set into out_dir/<case>/<test>.csv, diagnoses it with the effect withheld
// (baseline refitted from `truth`) and collects the confusion table. Writes each case's
// report into out_dir/<case>/report through settings.write_case_report.
SelfCheckResult run_engine_self_check(const CalibrationJob& job, Evaluator& evaluator, const ParamValues& truth,
                                      const EngineSelfCheckSettings& settings, const std::filesystem::path& out_dir);

}  // namespace graincal::diagnosis
