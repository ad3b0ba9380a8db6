#pragma once
// Runs a ProcessSpec as one Slurm batch job: the same contract as run_process (blocks until it
// ends, on_tick about once a second, *cancel ends it early), through sbatch, squeue/scontrol
// (sacct where the cluster keeps accounting) and scancel. Knows nothing of LIGGGHTS.
#include <atomic>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "core/error.hpp"
#include "core/executor.hpp"
#include "runner/process.hpp"

namespace graincal {

// Files the executor keeps in the run's work_dir.
inline constexpr const char* kSlurmScript = "slurm_job.sh";         // the batch script
inline constexpr const char* kSlurmJobIdFile = "slurm_job_id";     // the submitted job's id
inline constexpr const char* kSlurmExitCodeFile = "slurm_exit_code";  // written by the script at its end

// What Slurm says of a job: its state word ("" when Slurm no longer knows it) and, once it
// ended, the exit code and signal of its batch script ("ExitCode=A:B").
struct SlurmJobStatus {
  std::string state;
  std::optional<int> exit_code;
  int signal = 0;
  double run_time_s = 0;     // how long it has run (scontrol's RunTime), so a restart keeps counting
  bool in_work_dir = false;  // its WorkDir is the folder asked about
};
// `scontrol show job -o <id>`'s line, and `sacct -n -X -P -o State,ExitCode,WorkDir`'s (the
// fallback once slurmctld forgot the job, where the cluster keeps accounting); nullopt when
// the text holds no job.
std::optional<SlurmJobStatus> parse_scontrol_job(const std::string& text, const std::filesystem::path& work_dir);
std::optional<SlurmJobStatus> parse_sacct_job(const std::string& text, const std::filesystem::path& work_dir);
// "[days-]hh:mm:ss" in seconds (0 for anything else).
double slurm_duration_s(const std::string& text);

// The batch script of `spec`: its environment exported and its argv run, each word shell-quoted,
// then the exit code written to kSlurmExitCodeFile. Throws ConfigError for an environment name
// that is not a shell identifier.
std::string slurm_batch_script(const ProcessSpec& spec);

// Throws ConfigError for a partition, account or extra option that fails the checks of
// core/executor.hpp (the job reader checks them with file and line; this guards other callers).
void check_slurm_options(const SlurmOptions& options);

// The sbatch command line that submits `script` for `spec` (partition, account, time, tasks,
// extra options), after check_slurm_options.
std::vector<std::string> sbatch_command(const ProcessSpec& spec, const SlurmOptions& options,
                                        const std::filesystem::path& script);

// Writes the batch script into spec.work_dir, submits it and records the job id in
// kSlurmJobIdFile. The id, or why sbatch refused (its output).
tl::expected<std::string, std::string> submit_slurm_job(const ProcessSpec& spec, const SlurmOptions& options);

// The job recorded in work_dir that run_slurm would pick up instead of submitting again: one
// still queued or running, or one whose script ran to its end (kSlurmExitCodeFile) and whose
// output is there.
std::optional<std::string> resumable_slurm_job(const std::filesystem::path& work_dir,
                                               const std::filesystem::path& output_path);

// Submits spec as a batch job, or picks up resumable_slurm_job, and waits for it. Exit code
// from the script's kSlurmExitCodeFile (else Slurm's ExitCode); timed_out when Slurm says
// TIMEOUT or the limit (options.time_limit_s, else spec.time_limit_s, counted from the job's
// start, not its time in the queue, also for a job picked up from an earlier session) passes, and then it is scancelled; failed_to_start with
// sbatch's output in `message` when it refuses the job. *cancel true scancels the job
// (cancelled); a job ended from outside (scancel by hand, NODE_FAIL, BOOT_FAIL, PREEMPTED, or
// one Slurm forgot without an exit code) is cancelled too, with the reason in `message`.
ProcessOutcome run_slurm(const ProcessSpec& spec, const SlurmOptions& options,
                         const std::function<void(double elapsed_s)>& on_tick = {},
                         const std::atomic<bool>* cancel = nullptr);

// Scancels the jobs this process submitted or picked up and has not seen end, once the sbatch
// calls under way (at most wait_for_sbatch_s) have returned (Ctrl-C: runner/interrupt.hpp).
void cancel_slurm_jobs_in_flight(double wait_for_sbatch_s = 30);
std::size_t slurm_jobs_in_flight();
// Successful sbatch calls of this process (what a restart must not repeat).
int slurm_submissions();

}  // namespace graincal
