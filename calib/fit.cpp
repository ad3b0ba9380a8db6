// calib fit job.toml: calibrate the free parameters against the job's measured curves.
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "evaluate/engines.hpp"
#include "report/calibration_report.hpp"
#include "io/config.hpp"

namespace graincal::cli {

void register_fit(CLI::App& app) {
  struct Options {
    std::string job_file, out_dir;
    JobRunOptions run;
    int max_evaluations = 0;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("fit", "fit DEM parameters to measured oedometer curves (resumes from its run folder)");
  cmd->add_option("job", options->job_file, "calibration job (TOML)")->required()->check(CLI::ExistingFile);
  add_job_run_options(cmd, options->run);
  cmd->add_option("--out", options->out_dir, "where result.json and the plots go (default: <run_dir>/result)");
  cmd->add_option("--max-evaluations", options->max_evaluations, "override the optimizer's evaluation budget");
  cmd->callback([options] {
    run_command([&] {
      CalibrationJob job = load_job_file(options->job_file);
      if (options->max_evaluations > 0) job.optimizer.max_evaluations = options->max_evaluations;
      // The engine is part of the run folder: the two engines never share cache entries anyway.
      const auto engine = engine_for_job(job, options->run);
      ProgressBoard board(std::cerr);
      Evaluator evaluator(*engine, job.run_dir, simulations_at_once(job), &board, job.executor.retries);
      const CalibrationResult result = calibrate(job, evaluator, board);
      const std::filesystem::path out = options->out_dir.empty() ? job.run_dir / "result" : std::filesystem::path(options->out_dir);
      write_calibration_outputs(job, result, out);
      std::cout << fmt::format("best fit after {} evaluations ({} simulations run, {} from cache), nrmse {:.4g}\n",
                               result.optimization.evaluations, result.simulations_run, result.cache_hits, result.best.nrmse);
      for (const auto& p : result.parameters)
        std::cout << fmt::format("  {:<22} {:.5g}   95% [{:.5g}, {:.5g}]{}\n", p.name, p.value, p.lower_95, p.upper_95,
                                 p.identifiable ? "" : "   NOT PINNED: " + p.reason +
                                                           (p.suggestion.empty() ? "" : "; try " + p.suggestion));
      for (const auto& t : job.tests)
        if (t.frame)
          std::cout << fmt::format("  {}: frame travel from blank test {} subtracted (compliance {:.4g} mm/kN)\n", t.name,
                                   t.blank_test_path.string(), t.frame->compliance_m_per_n * 1e6);
      for (const auto& w : result.warnings) std::cout << fmt::format("  warning: {}\n", w);
      for (std::size_t t = 0; t < result.checks.size(); ++t)
        for (const auto& c : result.checks[t])
          for (const auto& w : c.warnings) std::cout << fmt::format("  warning ({}): {}\n", job.tests[t].name, w);
      std::cout << fmt::format("results in {} (the report: {})\n", out.string(), (out / "report.md").string());
      set_exit_code(result.best.failed ? 1 : 0);
    });
  });
}

}  // namespace graincal::cli
