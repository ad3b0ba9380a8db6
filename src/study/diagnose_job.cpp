#include "study/diagnose_job.hpp"

#include <fmt/format.h>

#include "diagnosis/effects/registry.hpp"
#include "diagnosis/progress_lines.hpp"
#include "study/engine_diagnosis.hpp"

namespace graincal::diagnosis {
namespace fs = std::filesystem;

DiagnoseJobResult diagnose_job(const CalibrationJob& job, const DiagnoseJobOptions& options, Evaluator& evaluator,
                               ProgressBoard& board, const fs::path& selfcheck_dir) {
  const DiagnosisJobSettings& table = job.diagnosis;
  DiagnoseJobResult out;
  out.evaluations = options.evaluations.value_or(table.evaluations);
  const int baseline_evaluations = options.baseline_evaluations.value_or(table.baseline_evaluations);
  const int noise_replicates = options.noise_replicates.value_or(table.noise_replicates);

  // The baseline: the fit's optimum, or a short fit now.
  const fs::path result_json = options.baseline_file.empty() ? job.run_dir / "result" / "result.json" : options.baseline_file;
  ParamValues baseline = options.baseline ? *options.baseline : read_baseline(result_json);
  out.baseline_source = options.baseline ? "the values given" : "the fit in " + result_json.string();
  if (baseline.empty()) {
    CalibrationJob short_job = job;
    short_job.optimizer.max_evaluations = baseline_evaluations;
    board.message(fmt::format("no {}: fitting the baseline first ({} evaluations)", result_json.string(), baseline_evaluations));
    const CalibrationResult fit = calibrate(short_job, evaluator, board);
    if (options.write_baseline_fit) options.write_baseline_fit(fit, short_job);
    for (std::size_t k = 0; k < job.free.size(); ++k) baseline[job.free[k].name] = fit.best.physical[k];
    out.baseline_source = fmt::format("a baseline fit of {} evaluations made by this command", baseline_evaluations);
  }
  // A fit of k parameters needs its first difference Jacobian (k points, LM's first batch)
  // and a few steps: with fewer, every candidate returns the same baseline step. At least
  // 2k + 3 with k = baseline parameters + 1.
  const int min_evaluations = 2 * (static_cast<int>(job.free.size()) + 1) + 3;
  if (out.evaluations < min_evaluations) {
    board.message(fmt::format("{} evaluations per candidate fit is below what one needs (2k+3); using {}", out.evaluations,
                              min_evaluations));
    out.evaluations = min_evaluations;
  }
  DiagnosisSettings settings = dem_diagnosis_profile(out.evaluations);
  settings.optimizer.algorithm = table.algorithm;
  settings.decisive.simulate_variants = table.variant_tests;
  ProgressLines progress_lines([&board](const std::string& line) { board.message(line); });
  settings.observer = &progress_lines;
  // An effect the measurements are corrected for (a blank test's frame travel), or that the
  // job's tests cannot run (clumps on a levelled bed), is no candidate.
  exclude_corrected_effects(job.tests, settings.candidates);
  for (const Effect& effect : effect_registry())
    if (std::string cannot = effect.cannot_run(job.tests); !cannot.empty() && !settings.candidates.corrected.count(effect.name))
      settings.candidates.not_candidates[effect.name] = "the job cannot run it: " + cannot;
  out.budget_text = fmt::format(
      "DEM budget: {} prediction(s) per candidate fit and {} for the baseline refit ({} from the "
      "baseline optimum), {} more for each of the {} best candidates' second descent, each running {} test(s) x {} "
      "packing seed(s); held-out fits (baseline and candidate) for at most {} candidate(s) that explain the gap on the "
      "fitting data; finite-difference step {} of the unit box; packing-noise band measured "
      "once from {} replicates at the baseline (packings; in a self-check sharing the job's single seed, perturbed "
      "runs of it).",
      out.evaluations, settings.baseline.max_evaluations,
      table.algorithm == "regression" ? "the regression search" : "least squares", settings.polish.evaluations, settings.polish.count,
      job.tests.size(), job.packing_seeds.size(), settings.holdout.leaders, settings.jacobian_step, noise_replicates);

  if (options.selfcheck) {
    EngineSelfCheckSettings sc;
    sc.diagnosis = settings;
    // A case judges the verdict; simulating a second cylinder for it would only add cost.
    sc.diagnosis.decisive.simulate_variants = false;
    sc.effects = options.selfcheck_effects.value_or(table.selfcheck.effects);
    sc.include_null = options.include_null.value_or(table.selfcheck.include_null);
    sc.withheld = options.withheld.value_or(table.selfcheck.withheld);
    sc.synthetic_seed = table.selfcheck.lab_packing_seed;
    sc.measure_wall_forces = table.selfcheck.measure_wall_forces;
    sc.blank_test = table.selfcheck.blank_test;
    sc.planted_values = ParamValues(table.selfcheck.planted.begin(), table.selfcheck.planted.end());
    sc.noise_probe_replicates = noise_replicates;
    sc.command = options.command;
    sc.write_case_report = options.write_case_report;
    if (table.selfcheck.start_from_fit)
      sc.fit_lab = [&](const CalibrationJob& lab) {
        board.message(fmt::format("fitting the synthetic lab as `calib fit` would ({} evaluations) in {}",
                                  lab.optimizer.max_evaluations, lab.run_dir.string()));
        const CalibrationResult fit = calibrate(lab, evaluator, board);
        ParamValues fitted;
        for (std::size_t k = 0; k < lab.free.size(); ++k) fitted[lab.free[k].name] = fit.best.physical[k];
        return fitted;
      };
    out.selfcheck = run_engine_self_check(job, evaluator, baseline, sc, selfcheck_dir);
    return out;
  }
  require_measurements(job);
  EngineDiagnosisModel model(job, evaluator);
  if (noise_replicates > 0) {
    board.message(fmt::format("measuring the packing-noise band at the baseline ({} packings)", noise_replicates));
    model.measure_noise(baseline, noise_replicates);
    for (std::size_t t = 0; t < job.tests.size(); ++t)
      board.message(fmt::format("packing-noise band of test {}: {} degrees of freedom", job.tests[t].name, model.noise_dof(t)));
  }
  // The baseline is refitted on the diagnosis residuals (which add the observables to the
  // fit's curves) from the fit's optimum with the candidates' budget, so that a candidate
  // is never credited with what the baseline fit left unconverged.
  settings.baseline.refit = true;
  const TestSet measured = measured_test_set(job);
  out.diagnosis = diagnose(model, measured, baseline, settings);
  if (options.confirm_evaluator) {
    EngineDiagnosisModel reference(job, *options.confirm_evaluator);
    const std::string engine = options.confirm_evaluator->engine().name();
    // The same noise probe on the reference, so that its gap beyond noise is measured alike.
    if (noise_replicates > 0) {
      board.message(fmt::format("measuring the packing-noise band on {} ({} packings)", engine, noise_replicates));
      reference.measure_noise(out.diagnosis->baseline.values, noise_replicates);
    }
    board.message(fmt::format("confirming the baseline and the two leading candidates on {}", engine));
    out.confirmation = confirm_diagnosis(*out.diagnosis, model, reference, measured, settings.segments, 2,
                                         evaluator.engine().name(), engine);
    board.message(out.confirmation->summary);
  }
  out.predictions = model.predictions();
  out.failed_predictions = model.failed_predictions();
  return out;
}

}  // namespace graincal::diagnosis
