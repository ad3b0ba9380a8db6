#pragma once
// Where simulations run: the local pool (subprocesses of graincal) or a Slurm cluster (each
// run one sbatch job). Plain settings here; the launchers are in runner/launcher.hpp.
#include <optional>
#include <string>
#include <vector>

namespace graincal {

struct SlurmOptions {
  std::string partition;         // --partition; empty: the cluster's default
  std::string account;           // --account; empty: the user's default
  double time_limit_s = 0;       // --time and our own watchdog; 0: each run's wall_time_limit_s
  int tasks_per_run = 0;         // --ntasks; 0: the engine's mpi_ranks
  int cpus_per_task = 1;         // --cpus-per-task
  std::vector<std::string> extra_args;  // further sbatch options, each passing sbatch_arg_problem
  double poll_interval_s = 1.0;  // squeue / scontrol polls
};

struct ExecutorSettings {
  enum class Kind { local, slurm };
  Kind kind = Kind::local;
  int max_queued = 0;  // slurm: runs submitted at once (the evaluator's N); 0: parallel_runs
  // A run killed by a signal or stopped at its time limit is tried this many more times
  // before it counts as failed (evaluate/evaluator.hpp).
  int retries = 1;
  SlurmOptions slurm;
};

std::string to_string(ExecutorSettings::Kind kind);
// "local" or "slurm"; anything else: nullopt.
std::optional<ExecutorSettings::Kind> executor_kind_from_string(const std::string& text);

// Why `name` is no Slurm partition, account, QOS or constraint name graincal passes on
// (nullopt: it is one): 1 to 64 characters of A-Z a-z 0-9 _ . - , the first a letter or digit.
// Checked strictly since the name travels to sbatch's command line.
std::optional<std::string> slurm_name_problem(const std::string& name);
// Why `arg` is not one of the sbatch options graincal passes on (nullopt: it is): --qos=NAME,
// --constraint=NAME, --reservation=NAME, --mem-per-cpu=N[K|M|G], --mem=N[K|M|G], --exclusive,
// --nice=N, with NAME as slurm_name_problem allows.
std::optional<std::string> sbatch_arg_problem(const std::string& arg);

}  // namespace graincal
