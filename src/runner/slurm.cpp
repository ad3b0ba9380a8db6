#include "runner/slurm.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <mutex>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "core/run_folder.hpp"
#include "core/text_file.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

std::mutex jobs_mutex;
std::set<std::string> jobs_in_flight;
std::atomic<int> submissions{0};
std::atomic<int> sbatch_running{0};  // sbatch calls under way, whose job is not yet in jobs_in_flight

void register_job(const std::string& id) {
  std::lock_guard guard(jobs_mutex);
  jobs_in_flight.insert(id);
}

// A job of this process's while run_slurm waits for it.
struct InFlight {
  explicit InFlight(std::string id) : id_(std::move(id)) { register_job(id_); }
  ~InFlight() {
    std::lock_guard guard(jobs_mutex);
    jobs_in_flight.erase(id_);
  }
  InFlight(const InFlight&) = delete;
  InFlight& operator=(const InFlight&) = delete;
  std::string id_;
};

struct Captured {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs a Slurm client (no shell: argv as it is) and returns what it printed.
Captured capture(const std::vector<std::string>& argv) {
  static std::atomic<int> counter{0};
  const fs::path dir = fs::temp_directory_path();
  const fs::path out = dir / fmt::format("graincal-slurm-{}-{}.txt", ::getpid(), counter++);
  const ProcessOutcome o = run_process(ProcessSpec{argv, dir, out, 60, {}});
  Captured c{o.exit_code, read_text_file(out)};
  std::error_code ignored;
  fs::remove(out, ignored);
  return c;
}

std::string shell_quote(const std::string& word) {
  std::string out = "'";
  for (char c : word) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string trimmed(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t\r\n");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t\r\n") - begin + 1);
}

SlurmJobStatus query(const std::string& id, const fs::path& work_dir = {}) {
  // slurmctld keeps a job for MinJobAge seconds after its end (default 300); scontrol asks it
  // directly and needs no accounting database, which a small cluster (and the local test
  // cluster) may lack.
  const Captured c = capture({"scontrol", "show", "job", "-o", id});
  if (c.exit_code == 0)
    if (auto status = parse_scontrol_job(c.output, work_dir)) return *status;
  // Aged out of slurmctld: the accounting database, where there is one.
  const Captured a = capture({"sacct", "-n", "-X", "-P", "-j", id, "-o", "State,ExitCode,WorkDir"});
  if (a.exit_code == 0)
    if (auto status = parse_sacct_job(a.output, work_dir)) return *status;
  return {};
}

bool is_waiting(const std::string& state) {
  return state == "PENDING" || state == "CONFIGURING" || state == "REQUEUED" || state == "REQUEUE_HOLD" ||
         state == "REQUEUE_FED" || state == "RESIZING" || state == "SUSPENDED" || state == "STOPPED";
}
bool is_running(const std::string& state) {
  return state == "RUNNING" || state == "COMPLETING" || state == "SIGNALING" || state == "STAGE_OUT";
}
// Ended from outside the run: a scancel (ours or by hand), the node, the scheduler.
bool is_cut_short(const std::string& state) {
  return state == "CANCELLED" || state == "NODE_FAIL" || state == "BOOT_FAIL" || state == "PREEMPTED";
}

std::optional<int> exit_code_file(const fs::path& work_dir) {
  std::istringstream in(read_text_file(work_dir / kSlurmExitCodeFile));
  int code = 0;
  if (in >> code) return code;
  return std::nullopt;
}

std::optional<std::string> recorded_job(const fs::path& work_dir) {
  const std::string id = trimmed(read_text_file(work_dir / kSlurmJobIdFile));
  if (std::regex_match(id, std::regex("[0-9]+"))) return id;
  return std::nullopt;
}

void scancel(const std::string& id) { capture({"scancel", id}); }

}  // namespace

double slurm_duration_s(const std::string& text) {
  std::smatch m;
  if (!std::regex_match(text, m, std::regex("(?:([0-9]+)-)?([0-9]+):([0-9]+):([0-9]+)"))) return 0;
  const double days = m[1].matched ? std::stod(m[1].str()) : 0;
  return ((days * 24 + std::stod(m[2].str())) * 60 + std::stod(m[3].str())) * 60 + std::stod(m[4].str());
}

std::optional<SlurmJobStatus> parse_scontrol_job(const std::string& text, const fs::path& work_dir) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("JobState=([A-Z_]+)"))) return std::nullopt;
  SlurmJobStatus status;
  status.state = m[1].str();
  if (std::regex_search(text, m, std::regex("(^|\\s)ExitCode=([0-9]+):([0-9]+)"))) {
    status.exit_code = std::stoi(m[2].str());
    status.signal = std::stoi(m[3].str());
  }
  if (std::regex_search(text, m, std::regex("RunTime=([0-9:-]+)"))) status.run_time_s = slurm_duration_s(m[1].str());
  // One line of "Key=value" fields; a path may hold spaces, so the field must end where the
  // next key (or the line) begins: "/tmp/my" is not "/tmp/my run".
  const std::string field = " WorkDir=" + work_dir.string();
  static const std::regex next_key("^(\\s*$| [A-Za-z/]+=)");
  for (auto at = text.find(field); at != std::string::npos && !status.in_work_dir; at = text.find(field, at + 1))
    status.in_work_dir = std::regex_search(text.substr(at + field.size()), next_key);
  return status;
}

std::optional<SlurmJobStatus> parse_sacct_job(const std::string& text, const fs::path& work_dir) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("^([A-Z_]+)[^|\\n]*\\|([0-9]+):([0-9]+)\\|([^\\n]*)"))) return std::nullopt;
  SlurmJobStatus status;
  status.state = m[1].str();
  status.exit_code = std::stoi(m[2].str());
  status.signal = std::stoi(m[3].str());
  status.in_work_dir = m[4].str() == work_dir.string();
  return status;
}

std::string slurm_batch_script(const ProcessSpec& spec) {
  static const std::regex identifier("[A-Za-z_][A-Za-z0-9_]*");
  std::string script = "#!/bin/sh\n# One run submitted by graincal (src/runner/slurm.cpp).\n";
  for (const auto& [key, value] : spec.environment) {
    if (!std::regex_match(key, identifier)) throw ConfigError("environment variable '" + key + "' is not a shell name");
    script += "export " + key + "=" + shell_quote(value) + "\n";
  }
  for (std::size_t k = 0; k < spec.argv.size(); ++k) {
    if (k > 0) script += ' ';
    script += shell_quote(spec.argv[k]);
  }
  // The exit code, for the executor (no accounting database needed), written atomically.
  script += fmt::format("\ncode=$?\necho \"$code\" > {0}.tmp && mv {0}.tmp {0}\nexit \"$code\"\n", kSlurmExitCodeFile);
  return script;
}

void check_slurm_options(const SlurmOptions& options) {
  for (const auto& [flag, name] : {std::pair{"partition", options.partition}, std::pair{"account", options.account}})
    if (!name.empty())
      if (auto problem = slurm_name_problem(name)) throw ConfigError(fmt::format("slurm {}: {}", flag, *problem));
  for (const auto& arg : options.extra_args)
    if (auto problem = sbatch_arg_problem(arg)) throw ConfigError("slurm extra_args: " + *problem);
}

std::vector<std::string> sbatch_command(const ProcessSpec& spec, const SlurmOptions& options, const fs::path& script) {
  check_slurm_options(options);
  const double limit_s = options.time_limit_s > 0 ? options.time_limit_s : spec.time_limit_s;
  // Slurm counts whole minutes; one more than our own watchdog needs, so that the watchdog
  // (which knows the run's own limit to the second) usually ends it and Slurm is the backstop.
  const long minutes = static_cast<long>(std::ceil(limit_s / 60.0)) + 1;
  // sbatch expands %j and the like in the output path; %% is a plain %.
  const std::string output = std::regex_replace(fs::absolute(spec.output_path).string(), std::regex("%"), "%%");
  std::vector<std::string> argv{"sbatch",
                                "--parsable",
                                "--job-name=graincal",
                                "--chdir=" + fs::absolute(spec.work_dir).string(),
                                "--output=" + output,
                                // A rerun's output starts empty, as run_process's does (a cluster
                                // may append by default: JobFileAppend), so no old ERROR line stays.
                                "--open-mode=truncate",
                                fmt::format("--time={}", minutes),
                                fmt::format("--ntasks={}", std::max(1, options.tasks_per_run)),
                                fmt::format("--cpus-per-task={}", std::max(1, options.cpus_per_task))};
  if (!options.partition.empty()) argv.push_back("--partition=" + options.partition);
  if (!options.account.empty()) argv.push_back("--account=" + options.account);
  argv.insert(argv.end(), options.extra_args.begin(), options.extra_args.end());
  argv.push_back(script.string());
  return argv;
}

tl::expected<std::string, std::string> submit_slurm_job(const ProcessSpec& spec, const SlurmOptions& options) {
  const fs::path work_dir = fs::absolute(spec.work_dir);
  fs::create_directories(work_dir);
  const fs::path script = work_dir / kSlurmScript;
  const std::vector<std::string> argv = sbatch_command(spec, options, script);
  std::error_code ignored;
  fs::remove(work_dir / kSlurmExitCodeFile, ignored);
  fs::remove(work_dir / kSlurmJobIdFile, ignored);
  write_file_atomically(script, slurm_batch_script(spec));
  // Counted until the new job is registered, so that a Ctrl-C meanwhile still cancels it.
  ++sbatch_running;
  struct Done {
    ~Done() { --sbatch_running; }
  } done;
  const Captured c = capture(argv);
  // --parsable prints "<id>" or "<id>;<cluster>" on a line of its own (warnings may precede it).
  std::smatch m;
  static const std::regex id_line("(^|\\n)([0-9]+)(;[^\\n]*)?\\s*$");
  if (c.exit_code != 0 || !std::regex_search(c.output, m, id_line)) {
    const std::string why = trimmed(c.output);
    return tl::unexpected(c.exit_code == 127 ? "sbatch not found (is Slurm installed? see scripts/slurm-local.sh)"
                                             : fmt::format("sbatch failed (exit code {}): {}", c.exit_code, why));
  }
  ++submissions;
  const std::string id = m[2].str();
  register_job(id);  // run_slurm's InFlight lets go of it
  write_file_atomically(work_dir / kSlurmJobIdFile, id + "\n");
  return id;
}

std::optional<std::string> resumable_slurm_job(const fs::path& work_dir, const fs::path& output_path) {
  const auto id = recorded_job(work_dir);
  if (!id) return std::nullopt;
  const SlurmJobStatus status = query(*id, fs::absolute(work_dir));
  const std::string& state = status.state;
  // A job of another folder: the id is stale (a cluster whose job ids started again at 1).
  if (!state.empty() && !status.in_work_dir) return std::nullopt;
  if (is_waiting(state) || is_running(state)) return id;
  // Ended: usable when its script ran to the end and left its output. After a scancel the
  // script may still record the killed command's 143 before the kill reaches it (seen in some
  // runs): so a job Slurm no longer knows counts only with an exit code below 128; a signalled
  // one (a cancel, or a crash that a rerun then repeats) is submitted again.
  const auto code = exit_code_file(work_dir);
  if (!code || !fs::exists(output_path) || is_cut_short(state) || state == "TIMEOUT" || state == "DEADLINE")
    return std::nullopt;
  if (state.empty() && *code >= 128) return std::nullopt;
  return id;
}

ProcessOutcome run_slurm(const ProcessSpec& spec, const SlurmOptions& options,
                         const std::function<void(double)>& on_tick, const std::atomic<bool>* cancel) {
  ProcessOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  const fs::path work_dir = fs::absolute(spec.work_dir);
  const double limit_s = options.time_limit_s > 0 ? options.time_limit_s : spec.time_limit_s;

  if (cancel && cancel->load()) {  // interrupted before it began: submit nothing
    outcome.cancelled = true;
    return outcome;
  }
  std::string id;
  if (auto earlier = resumable_slurm_job(work_dir, fs::absolute(spec.output_path))) {
    id = *earlier;  // a restart: the job a previous graincal submitted
  } else {
    auto submitted = submit_slurm_job(spec, options);
    if (!submitted) {
      outcome.failed_to_start = true;
      outcome.message = submitted.error();
      outcome.wall_time_s = elapsed();
      return outcome;
    }
    id = *submitted;
  }
  InFlight registered(id);

  std::optional<double> running_since_s;
  double next_poll = 0, next_tick = 1.0;
  SlurmJobStatus status;
  int unknown_polls = 0;
  while (true) {
    const double t = elapsed();
    const bool cancelled = cancel && cancel->load();
    const bool over = running_since_s && t - *running_since_s > limit_s;
    if (cancelled || over) {
      scancel(id);
      outcome.cancelled = cancelled;
      outcome.timed_out = !cancelled;
      outcome.signal = SIGKILL;
      break;
    }
    if (t >= next_poll) {
      next_poll = t + options.poll_interval_s;
      status = query(id);
      // The limit runs from the job's start: a restart picking up a running job goes on counting.
      if (is_running(status.state) && !running_since_s) running_since_s = t - status.run_time_s;
      const bool ended = !status.state.empty() && !is_waiting(status.state) && !is_running(status.state);
      // A job Slurm no longer knows (aged out, no accounting) has ended if its script said so;
      // half a minute of silence without that (slurmctld restarting is shorter) is a lost job.
      unknown_polls = status.state.empty() ? unknown_polls + 1 : 0;
      if (unknown_polls >= 30 && !exit_code_file(work_dir)) {
        outcome.cancelled = true;  // cut short from outside, nothing of the run's
        outcome.message = fmt::format("Slurm no longer knows job {} and it left no exit code", id);
        break;
      }
      if (ended || (status.state.empty() && exit_code_file(work_dir))) {
        if (status.state == "TIMEOUT" || status.state == "DEADLINE") {
          outcome.timed_out = true;
          outcome.signal = SIGKILL;
        } else if (is_cut_short(status.state)) {
          // Ended from outside (a scancel by hand, the node, the scheduler): not the run's fault,
          // whatever exit code the script recorded for the killed command (143 after a scancel).
          outcome.cancelled = true;
          outcome.message = fmt::format("Slurm job {} ended {} (not by graincal)", id, status.state);
        } else {
          // The script's own record first: Slurm's ExitCode of a batch job is the script's.
          for (int wait = 0; wait < 50 && !exit_code_file(work_dir); ++wait)
            std::this_thread::sleep_for(std::chrono::milliseconds(100));  // a shared file system's lag
          if (auto code = exit_code_file(work_dir)) {
            outcome.exit_code = *code;
          } else if (status.signal != 0) {
            outcome.signal = status.signal;
          } else {
            outcome.exit_code = status.exit_code.value_or(-1);
          }
          if (outcome.exit_code < 0 && outcome.signal == 0) {
            outcome.signal = SIGKILL;
            outcome.message = fmt::format("Slurm job {} ended {} without an exit code", id, status.state);
          }
        }
        break;
      }
    }
    if (on_tick && t >= next_tick) {
      on_tick(t);
      next_tick = t + 1.0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  outcome.wall_time_s = elapsed();
  return outcome;
}

void cancel_slurm_jobs_in_flight(double wait_for_sbatch_s) {
  // sbatch calls under way finish first: their jobs must not escape the scancel.
  const auto start = std::chrono::steady_clock::now();
  while (sbatch_running > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < wait_for_sbatch_s)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::vector<std::string> ids;
  {
    std::lock_guard guard(jobs_mutex);
    ids.assign(jobs_in_flight.begin(), jobs_in_flight.end());
  }
  if (ids.empty()) return;
  std::vector<std::string> argv{"scancel"};
  argv.insert(argv.end(), ids.begin(), ids.end());
  capture(argv);
}

std::size_t slurm_jobs_in_flight() {
  std::lock_guard guard(jobs_mutex);
  return jobs_in_flight.size();
}

int slurm_submissions() { return submissions.load(); }

}  // namespace graincal
