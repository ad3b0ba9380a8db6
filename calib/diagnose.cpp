// calib diagnose job.toml: after a baseline fit, locate the sim-to-real gap, try the candidate
// effects on the engine with a small evaluation budget, rank them and write the report.
// calib diagnose --selfcheck job.toml: plant each effect in synthetic data, diagnose with it
// withheld, print the confusion table (plus a null case).
#include <chrono>
#include <fstream>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "report/diagnosis_report.hpp"
#include "diagnosis/progress_lines.hpp"
#include "study/engine_diagnosis.hpp"
#include "commands.hpp"
#include "core/error.hpp"
#include "evaluate/engines.hpp"
#include "report/calibration_report.hpp"
#include "io/config.hpp"

namespace graincal::cli {
namespace fs = std::filesystem;

void register_diagnose(CLI::App& app) {
  struct Options {
    std::string job_file, engine, out_dir, baseline_file;
    int parallel = 0, evaluations = 8, baseline_evaluations = 12;
    int noise_replicates = diagnosis::kNoiseProbeReplicates;
    bool selfcheck = false, no_null = false;
    std::vector<std::string> effects;
    std::string command;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("diagnose", "locate the sim-to-real gap after a fit and rank candidate effects "
                                             "(resumes from the run folder's cache)");
  cmd->add_option("job", options->job_file, "calibration job (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--engine", options->engine, "override the job's engine: liggghts or native");
  cmd->add_option("--out", options->out_dir, "report folder (default: <run_dir>/diagnosis or <run_dir>/selfcheck)");
  cmd->add_option("--baseline", options->baseline_file, "the fit's result.json (default: <run_dir>/result/result.json)");
  cmd->add_option("--parallel", options->parallel, "simulations at once (default: the job's parallel_runs)");
  cmd->add_option("--evaluations", options->evaluations, "predictions per candidate fit (each runs tests x seeds simulations)");
  cmd->add_option("--baseline-evaluations", options->baseline_evaluations, "budget of the baseline fit when there is no result.json");
  cmd->add_option("--noise-replicates", options->noise_replicates,
                  "replicates that measure the packing-noise band once, at the baseline: packings (the job's "
                  "seeds, then new ones), or, in --selfcheck when the lab shares the job's single seed, perturbed "
                  "runs of that packing (0: each prediction's own replicates give its band)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--selfcheck", options->selfcheck, "plant each effect in synthetic data and check the diagnosis finds it");
  cmd->add_option("--effects", options->effects, "self-check only these effects")->delimiter(',');
  cmd->add_flag("--no-null", options->no_null, "self-check without the null case");
  cmd->callback([options] {
    run_command([&] {
      const auto start = std::chrono::steady_clock::now();
      CalibrationJob job = load_job_file(options->job_file);
      if (!options->engine.empty()) job.engine = options->engine;
      if (options->parallel > 0) job.parallel_runs = options->parallel;
      const auto engine = make_engine(job.engine, job.mpi_ranks, job.run_dir);
      ProgressBoard board(std::cerr);
      Evaluator evaluator(*engine, job.run_dir, job.parallel_runs, &board);

      // The baseline: the fit's optimum, or a short fit now.
      const fs::path result_json =
          options->baseline_file.empty() ? job.run_dir / "result" / "result.json" : fs::path(options->baseline_file);
      diagnosis::ParamValues baseline = diagnosis::read_baseline(result_json);
      std::string baseline_source = "the fit in " + result_json.string();
      if (baseline.empty()) {
        CalibrationJob short_job = job;
        short_job.optimizer.max_evaluations = options->baseline_evaluations;
        board.message(fmt::format("no {}: fitting the baseline first ({} evaluations)", result_json.string(),
                                  options->baseline_evaluations));
        const CalibrationResult fit = calibrate(short_job, evaluator, board);
        write_calibration_outputs(short_job, fit, job.run_dir / "result");
        for (std::size_t k = 0; k < job.free.size(); ++k) baseline[job.free[k].name] = fit.best.physical[k];
        baseline_source = fmt::format("a baseline fit of {} evaluations made by this command", options->baseline_evaluations);
      }
      // A fit of k parameters needs its first difference Jacobian (k points, LM's first batch)
      // and a few steps: with fewer, every candidate returns the same baseline step (seen on
      // LIGGGHTS with 6 for k = 3). At least 2k+3 with k = baseline parameters + 1.
      const int min_evaluations = 2 * (static_cast<int>(job.free.size()) + 1) + 3;
      if (options->evaluations < min_evaluations) {
        board.message(fmt::format("--evaluations {} is below what one candidate fit needs (2k+3); using {}",
                                  options->evaluations, min_evaluations));
        options->evaluations = min_evaluations;
      }
      diagnosis::DiagnosisSettings settings = diagnosis::dem_diagnosis_profile(options->evaluations);
      diagnosis::ProgressLines progress_lines([&board](const std::string& line) { board.message(line); });
      settings.observer = &progress_lines;
      const std::string budget_text = fmt::format(
          "DEM budget: {} prediction(s) per candidate fit and {} for the baseline refit (least squares from the "
          "baseline optimum), {} more for each of the {} best candidates' second descent, each running {} test(s) x {} "
          "packing seed(s); held-out fits (baseline and candidate) for at most {} candidate(s) that explain the gap on the fitting data; finite-difference step {} of the unit box; packing-noise band measured "
          "once from {} replicates at the baseline (packings; in a self-check sharing the job's single seed, perturbed "
          "runs of it).",
          options->evaluations, settings.baseline.max_evaluations, settings.polish.evaluations,
          settings.polish.count, job.tests.size(), job.packing_seeds.size(), settings.holdout.leaders,
          settings.jacobian_step, options->noise_replicates);

      if (options->selfcheck) {
        const fs::path out = options->out_dir.empty() ? job.run_dir / "selfcheck" : fs::path(options->out_dir);
        diagnosis::EngineSelfCheckSettings sc;
        sc.diagnosis = settings;
        sc.effects = options->effects;
        sc.include_null = !options->no_null;
        sc.noise_probe_replicates = options->noise_replicates;
        sc.write_case_report = [](const diagnosis::DiagnosisResult& d, const fs::path& dir) { diagnosis::write_report(d, dir); };
        sc.command = fmt::format("calib diagnose --selfcheck {} --engine {} --evaluations {}{}", options->job_file, job.engine,
                                 options->evaluations,
                                 options->effects.empty() ? "" : fmt::format(" --effects {}", fmt::join(options->effects, ",")));
        const auto r = diagnosis::run_engine_self_check(job, evaluator, baseline, sc, out);
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::string md = "# Diagnosis self-check (synthetic data)\n\n";
        md += fmt::format("Engine {}; baseline truth from {}. {}\n\n", job.engine, baseline_source, budget_text);
        md += "## Confusion table\n\n" + r.confusion_table() + "\n## Cases\n\n" + r.summary_table();
        md += fmt::format("\n{} of {} correct; {} simulations run, {} from cache; wall time {:.0f} s.\n", r.correct(),
                          r.cases.size(), evaluator.simulations_run(), evaluator.cache_hits(), wall);
        std::ofstream(out / "selfcheck.md") << md;
        std::cout << md;
        set_exit_code(r.correct() == r.cases.size() ? 0 : 1);
        return;
      }

      diagnosis::EngineDiagnosisModel model(job, evaluator);
      if (options->noise_replicates > 0) {
        board.message(fmt::format("measuring the packing-noise band at the baseline ({} packings)", options->noise_replicates));
        model.measure_noise(baseline, options->noise_replicates);
      }
      diagnosis::DiagnosisSettings ds = settings;
      // The baseline is refitted on the diagnosis residuals (which add the observables to the
      // fit's curves) from the fit's optimum with the candidates' budget, so that a candidate
      // is never credited with what the baseline fit left unconverged.
      ds.baseline.refit = true;
      const diagnosis::DiagnosisResult d = diagnosis::diagnose(model, diagnosis::measured_test_set(job), baseline, ds);
      const fs::path out = options->out_dir.empty() ? job.run_dir / "diagnosis" : fs::path(options->out_dir);
      const auto files = diagnosis::write_report(d, out);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const std::string budget_md = fmt::format(
          "\n## Evaluation budget\n\n{}\nBaseline from {}. {} predictions ({} failed), {} simulations run, {} from "
          "cache, wall time {:.0f} s.\n",
          budget_text, baseline_source, model.predictions(), model.failed_predictions(), evaluator.simulations_run(),
          evaluator.cache_hits(), wall);
      std::ofstream(files.markdown, std::ios::app) << budget_md;
      nlohmann::json j = diagnosis::to_json(d);
      j["budget"] = {{"evaluations_per_fit", options->evaluations}, {"tests", job.tests.size()},
                     {"packing_seeds", job.packing_seeds}, {"predictions", model.predictions()},
                     {"failed_predictions", model.failed_predictions()}, {"simulations_run", evaluator.simulations_run()},
                     {"cache_hits", evaluator.cache_hits()}, {"wall_time_s", wall}, {"baseline_source", baseline_source}};
      std::ofstream(files.json) << j.dump(2) << "\n";
      std::cout << d.verdict << "\n\n" << diagnosis::candidate_table_markdown(d) << budget_md
                << fmt::format("report in {}\n", files.markdown.string());
      set_exit_code(0);
    });
  });
}

}  // namespace graincal::cli
