// calib sweep job.toml: an apparatus run over a grid of wall and particle friction on the
// native kernel or LIGGGHTS; the dryer channel of the mixed-flow dryer paper (study/dryer_sweep.hpp).
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "io/dryer_job.hpp"
#include "report/dryer_plots.hpp"
#include "study/dryer_sweep.hpp"

namespace graincal::cli {

void register_sweep(CLI::App& app) {
  struct Options {
    std::string job_file, engine;
    int parallel = 0;
    double measure_s = 0;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("sweep",
                                 "the dryer channel (native kernel or LIGGGHTS) over a grid of wall and particle friction: mass flow, "
                                 "velocity field, dead zones and transit times per case");
  cmd->add_option("job", options->job_file, "sweep job (TOML), e.g. data/examples/dryer/job.toml")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--engine", options->engine,
                  "override the job's engine, native or liggghts; the results then go to <run_dir>-<engine>")
      ->check(CLI::IsMember({"native", "liggghts"}));
  cmd->add_option("--parallel", options->parallel, "simulations at once (default: the job's parallel_runs)");
  cmd->add_option("--measure", options->measure_s, "override the measured flow time, s")->check(CLI::Range(0.01, 1000.0));
  cmd->callback([options] {
    run_command([&] {
      DryerJob job = load_dryer_job(options->job_file);
      if (!options->engine.empty() && options->engine != job.engine) {
        job.engine = options->engine;
        job.run_dir += "-" + job.engine;
      }
      if (options->parallel > 0) job.parallel_runs = options->parallel;
      if (options->measure_s > 0) job.base.flow.measure_s = options->measure_s;
      if (const auto problem = find_dryer_problem(job.base))
        throw ConfigError(fmt::format("--measure {}: [{}] {}: {}", options->measure_s, problem->section, problem->field,
                                      problem->message));
      const DryerSweep sweep = run_dryer_sweep(job, [](const std::string& line) { std::cerr << line << "\n"; });
      write_dryer_sweep_files(sweep);
      const auto plots = plot_dryer_sweep(sweep);
      std::cout << format_dryer_sweep(sweep);
      std::cout << fmt::format("written to {} (sweep.json, sweep_table.csv, fields/, {} plots; ParaView: "
                               "cases/<case>/vtk/particles.pvd, channel.vtp, flow_field.vti)\n",
                               job.run_dir.string(), plots.size());
      set_exit_code(sweep.failed == 0 ? 0 : 1);
    }, 1);
  });
}

}  // namespace graincal::cli
