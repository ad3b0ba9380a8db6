// calib run scenario.toml: one simulation, its checks and its curve.
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/job.hpp"
#include "core/scenario_json.hpp"
#include "evaluate/checks.hpp"
#include "evaluate/engines.hpp"
#include "evaluate/evaluator.hpp"
#include "io/config.hpp"

namespace graincal::cli {

void register_run(CLI::App& app) {
  struct Options {
    std::string scenario_file, engine = "liggghts", work = "runs/single";
    unsigned seed = 1;
    int mpi_ranks = 1;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("run", "run one oedometer simulation and report its checks");
  cmd->add_option("scenario", options->scenario_file, "scenario (TOML)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--engine", options->engine, "liggghts or native");
  cmd->add_option("--seed", options->seed, "packing seed");
  cmd->add_option("--mpi", options->mpi_ranks, "MPI ranks for LIGGGHTS");
  cmd->add_option("--work", options->work, "run folder (cached)");
  cmd->callback([options] {
    run_command([&] {
      Scenario s = load_scenario_file(options->scenario_file);
      s.packing_seed = options->seed;
      const auto engine = make_engine(options->engine, options->mpi_ranks, options->work);
      ProgressBoard board(std::cerr);
      Evaluator evaluator(*engine, options->work, 1, &board);
      auto outcome = evaluator.run_all({s}).front();
      if (!outcome.result) {
        std::cerr << fmt::format("error: the simulation failed ({}): {}\n", to_string(outcome.result.error().kind),
                                 outcome.result.error().message);
        set_exit_code(1);
        return;
      }
      const auto& r = *outcome.result;
      const RunChecks checks = check_run(s, r);
      auto j = to_json(checks);
      j["particle_count"] = r.particle_count;
      j["wall_time_s"] = r.wall_time_s;
      j["steps"] = r.steps;
      j["particle_steps_per_s"] = r.wall_time_s > 0 ? r.steps * static_cast<double>(r.particle_count) / r.wall_time_s : 0;
      j["folder"] = evaluator.folder_of(outcome.key).string();
      std::cout << j.dump(2) << "\n";
    });
  });
}

}  // namespace graincal::cli
