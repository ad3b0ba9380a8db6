// calib diagnose job.toml: after a fit, locate the sim-to-real gap, try the candidate effects
// on the engine with a small evaluation budget, rank them and write the report.
// calib diagnose --selfcheck job.toml: plant each effect in synthetic data, diagnose with it
// withheld, print the confusion table (plus a null case).
#include <chrono>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "evaluate/engines.hpp"
#include "io/config.hpp"
#include "report/calibration_report.hpp"
#include "report/diagnosis_report.hpp"
#include "study/diagnose_job.hpp"

namespace graincal::cli {
namespace fs = std::filesystem;

void register_diagnose(CLI::App& app) {
  struct Options {
    std::string job_file, out_dir, baseline_file;
    JobRunOptions run;
    std::optional<int> evaluations, baseline_evaluations, noise_replicates;
    bool selfcheck = false, no_null = false;
    std::vector<std::string> effects, withheld;
    std::string confirm_engine;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("diagnose", "locate the sim-to-real gap after a fit and rank candidate effects "
                                             "(resumes from the run folder's cache)");
  cmd->add_option("job", options->job_file, "calibration job (TOML)")->required()->check(CLI::ExistingFile);
  add_job_run_options(cmd, options->run);
  cmd->add_option("--out", options->out_dir, "report folder (default: <run_dir>/diagnosis or <run_dir>/selfcheck)");
  cmd->add_option("--baseline", options->baseline_file, "the fit's result.json (default: <run_dir>/result/result.json)");
  cmd->add_option("--evaluations", options->evaluations,
                  "predictions per candidate fit, each running tests x seeds simulations (default: [diagnosis] evaluations)");
  cmd->add_option("--baseline-evaluations", options->baseline_evaluations,
                  "budget of the baseline fit when there is no result.json (default: [diagnosis] baseline_evaluations)");
  cmd->add_option("--noise-replicates", options->noise_replicates,
                  "replicates that measure the packing-noise band once, at the baseline: packings (the job's "
                  "seeds, then new ones), or, in --selfcheck when the lab shares the job's single seed, perturbed "
                  "runs of that packing (0: each prediction's own replicates give its band; default: [diagnosis] "
                  "noise_replicates)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--selfcheck", options->selfcheck, "plant each effect in synthetic data and check the diagnosis finds it");
  cmd->add_option("--effects", options->effects, "self-check only these effects (default: [diagnosis.selfcheck] effects)")
      ->delimiter(',');
  cmd->add_flag("--no-null", options->no_null, "self-check without the null case");
  cmd->add_option("--withhold", options->withheld,
                  "self-check cases that plant these effects and withhold them from the candidates (leave one effect "
                  "out: the verdict must be an unexplained gap; default: [diagnosis.selfcheck] withheld)")
      ->delimiter(',');
  cmd->add_option("--confirm-engine", options->confirm_engine,
                  "re-score the baseline and the two leading candidates on this engine (liggghts or native) after "
                  "the diagnosis: a fast engine explores, the reference confirms")
      ->check(CLI::IsMember({"liggghts", "native"}));
  cmd->callback([options] {
    run_command([&] {
      const auto start = std::chrono::steady_clock::now();
      CalibrationJob job = load_job_file(options->job_file);
      const auto engine = engine_for_job(job, options->run);
      ProgressBoard board(std::cerr);
      Evaluator evaluator(*engine, job.run_dir, simulations_at_once(job), &board, job.executor.retries);

      diagnosis::DiagnoseJobOptions o;
      o.evaluations = options->evaluations;
      o.baseline_evaluations = options->baseline_evaluations;
      o.noise_replicates = options->noise_replicates;
      o.selfcheck = options->selfcheck;
      if (!options->effects.empty()) o.selfcheck_effects = options->effects;
      if (options->no_null) o.include_null = false;
      if (!options->withheld.empty()) o.withheld = options->withheld;
      o.baseline_file = options->baseline_file;
      o.write_baseline_fit = [](const CalibrationResult& fit, const CalibrationJob& fitted) {
        write_calibration_outputs(fitted, fit, fitted.run_dir / "result");
      };
      o.write_case_report = [](const diagnosis::DiagnosisResult& d, const fs::path& dir) { diagnosis::write_report(d, dir); };
      o.command = fmt::format("calib diagnose --selfcheck {} --engine {}{}{}{}", options->job_file, job.engine,
                              options->evaluations ? fmt::format(" --evaluations {}", *options->evaluations) : "",
                              options->effects.empty() ? "" : fmt::format(" --effects {}", fmt::join(options->effects, ",")),
                              options->withheld.empty() ? "" : fmt::format(" --withhold {}", fmt::join(options->withheld, ",")));
      const fs::path out = !options->out_dir.empty() ? fs::path(options->out_dir)
                                                     : job.run_dir / (options->selfcheck ? "selfcheck" : "diagnosis");
      std::unique_ptr<Engine> confirm_engine;
      std::unique_ptr<Evaluator> confirm_evaluator;
      if (!options->confirm_engine.empty()) {
        if (options->selfcheck) throw ConfigError("--confirm-engine confirms a diagnosis, not a self-check");
        CalibrationJob reference_job = job;
        JobRunOptions reference_run = options->run;
        reference_run.engine = options->confirm_engine;
        confirm_engine = engine_for_job(reference_job, reference_run);
        confirm_evaluator = std::make_unique<Evaluator>(*confirm_engine, job.run_dir, simulations_at_once(job), &board,
                                                              job.executor.retries);
        o.confirm_evaluator = confirm_evaluator.get();
      }
      const auto r = diagnosis::diagnose_job(job, o, evaluator, board, out);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cout << diagnosis::write_diagnose_job_outputs(job, r, {evaluator.simulations_run(), evaluator.cache_hits(), wall}, out);
      set_exit_code(r.selfcheck && r.selfcheck->correct() != r.selfcheck->cases.size() ? 1 : 0);
    });
  });
}

}  // namespace graincal::cli
