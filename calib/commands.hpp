#pragma once
#include <CLI/CLI.hpp>

#include <functional>
#include <memory>
#include <string>

#include "core/engine.hpp"
#include "core/job.hpp"

namespace graincal::cli {
// Each subcommand file defines one register_* function; register_all calls them all.
void register_all(CLI::App& app);
// The exit code set by the subcommand that ran.
int exit_code();
void set_exit_code(int code);
// A run folder that cannot take files (full, read-only) ends a command with this code
// (sysexits' EX_TEMPFAIL: the same command again, once the disk is fixed, goes on).
inline constexpr int kExitRunFolder = 75;
// Runs a subcommand's body. A configuration error prints "error: ..." and exits 2, a run
// folder that cannot take files exits kExitRunFolder; any other exception does the same with
// other_error_code, or propagates when that is 0.
void run_command(const std::function<void()>& body, int other_error_code = 0);

// The options of the commands that run a job's simulations (fit, diagnose, sensitivity).
struct JobRunOptions {
  std::string engine, executor;
  int parallel = 0;
};
void add_job_run_options(CLI::App* cmd, JobRunOptions& options);
// Applies them to the job (--parallel sets the runs at once of either executor), installs the
// Ctrl-C handler (which scancels the job's Slurm jobs) and makes the job's engine.
std::unique_ptr<Engine> engine_for_job(CalibrationJob& job, const JobRunOptions& options);
}  // namespace graincal::cli
