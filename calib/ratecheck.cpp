// calib ratecheck job.toml: how far faster preload and loading stages move one test's curve
// against the packing band, and the fastest speed-ups a fit can use (study/rate_check.hpp).
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/text_file.hpp"
#include "evaluate/engines.hpp"
#include "io/config.hpp"
#include "study/rate_check.hpp"

namespace graincal::cli {

void register_ratecheck(CLI::App& app) {
  struct Options {
    std::string job_file, engine;
    std::vector<double> preload{2, 4, 8}, loading{2};
    int parallel = 0, test = 1;
    std::size_t seeds = 2;
    double tolerance = 0.5;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "ratecheck", "compress one test's packings at the job's speed-ups and faster, and say which speed-ups keep "
                   "the curve within the packing band");
  cmd->add_option("job", options->job_file, "calibration job (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--engine", options->engine, "override the job's engine: liggghts or native");
  cmd->add_option("--parallel", options->parallel, "simulations at once (default: the job's parallel_runs)");
  cmd->add_option("--test", options->test, "which [[test]] of the job, from 1 (default 1)");
  cmd->add_option("--seeds", options->seeds, "how many of the job's packing seeds (default 2, at least 2)");
  cmd->add_option("--preload-factors", options->preload, "multiples of preload_speedup to try (default 2,4,8)")
      ->delimiter(',');
  cmd->add_option("--loading-factors", options->loading, "multiples of piston_speedup to try (default 2)")->delimiter(',');
  cmd->add_option("--tolerance", options->tolerance,
                  "largest shift, as a fraction of the packing band, that passes (default 0.5)");
  cmd->callback([options] {
    run_command([&] {
      CalibrationJob job = load_job_file(options->job_file);
      if (!options->engine.empty()) job.engine = options->engine;
      if (options->parallel > 0) job.parallel_runs = options->parallel;
      RateCheckSettings settings;
      if (options->test < 1) throw ConfigError("--test counts from 1");
      settings.test = static_cast<std::size_t>(options->test - 1);
      settings.seeds = options->seeds;
      settings.preload_factors = options->preload;
      settings.loading_factors = options->loading;
      settings.tolerance = options->tolerance;
      const auto engine = make_engine(job.engine, job.mpi_ranks, job.run_dir);
      ProgressBoard board(std::cerr);
      Evaluator evaluator(*engine, job.run_dir, job.parallel_runs, &board, job.executor.retries);
      const RateCheckResult result =
          check_rates(job, evaluator, settings, [](const std::string& line) { std::cerr << line << "\n"; });
      const auto file = job.run_dir / "rate_check.json";
      write_text_file(file, result.to_json().dump(2) + "\n");
      std::cout << format_rate_check(result) << fmt::format("written to {}\n", file.string());
      set_exit_code(0);
    }, 1);
  });
}

}  // namespace graincal::cli
