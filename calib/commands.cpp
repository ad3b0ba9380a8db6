#include "commands.hpp"

#include <iostream>

#include "core/error.hpp"
#include "core/run_folder.hpp"
#include "evaluate/engines.hpp"
#include "runner/interrupt.hpp"

namespace graincal::cli {
namespace {
int g_exit_code = 0;
}
int exit_code() { return g_exit_code; }
void set_exit_code(int code) { g_exit_code = code; }

void run_command(const std::function<void()>& body, int other_error_code) {
  try {
    body();
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    set_exit_code(2);
  } catch (const RunFolderError& e) {
    std::cerr << "error: " << e.what() << "\n";
    set_exit_code(kExitRunFolder);
  } catch (const std::exception& e) {
    if (other_error_code == 0) throw;
    std::cerr << "error: " << e.what() << "\n";
    set_exit_code(other_error_code);
  }
}

void add_job_run_options(CLI::App* cmd, JobRunOptions& options) {
  cmd->add_option("--engine", options.engine, "override the job's engine: liggghts or native");
  cmd->add_option("--executor", options.executor,
                  "override the job's [executor] kind: local (subprocesses) or slurm (one sbatch job per run)");
  cmd->add_option("--parallel", options.parallel,
                  "simulations at once; under Slurm the jobs queued at once (default: the job's parallel_runs, or "
                  "[executor] max_queued)");
}

std::unique_ptr<Engine> engine_for_job(CalibrationJob& job, const JobRunOptions& options) {
  if (!options.engine.empty()) job.engine = options.engine;
  if (!options.executor.empty()) set_executor_kind(job, options.executor);
  if (options.parallel > 0) job.parallel_runs = job.executor.max_queued = options.parallel;
  install_interrupt_handler();
  return make_engine(job.engine, job.mpi_ranks, job.run_dir, job.executor, interrupt_flag());
}

// One line per subcommand file.
void register_fit(CLI::App& app);
void register_synth(CLI::App& app);
void register_run(CLI::App& app);
void register_crosscheck(CLI::App& app);
void register_sensitivity(CLI::App& app);
void register_diagnose(CLI::App& app);
void register_init(CLI::App& app);
void register_ratecheck(CLI::App& app);
void register_rev(CLI::App& app);
void register_micromacro(CLI::App& app);
void register_sweep(CLI::App& app);

void register_all(CLI::App& app) {
  register_init(app);
  register_fit(app);
  register_synth(app);
  register_run(app);
  register_ratecheck(app);
  register_crosscheck(app);
  register_sensitivity(app);
  register_diagnose(app);
  register_rev(app);
  register_micromacro(app);
  register_sweep(app);
}
}  // namespace graincal::cli
