#include "runner/process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

namespace graincal {

ProcessOutcome run_process(const ProcessSpec& spec, const std::function<void(double)>& on_tick,
                           const std::atomic<bool>* cancel) {
  ProcessOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  // Resolve paths before the child changes folder.
  const std::filesystem::path output_path = std::filesystem::absolute(spec.output_path);
  const std::filesystem::path work_dir = std::filesystem::absolute(spec.work_dir);
  std::vector<std::string> env_strings;
  for (const auto& [key, value] : spec.environment) env_strings.push_back(key + "=" + value);

  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) {
    outcome.failed_to_start = true;
    return outcome;
  }
  if (pid == 0) {
    // Child: own process group so that a time-out can kill mpirun and all its ranks; that
    // group no longer gets the terminal's Ctrl-C, so the child is told to end when the thread
    // that started it dies (a killed calibration left its LIGGGHTS runs going, holding both cores).
    setpgid(0, 0);
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent) _exit(125);
    if (chdir(work_dir.c_str()) != 0) _exit(126);
    const int fd = open(output_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) _exit(126);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    close(fd);
    const int null_fd = open("/dev/null", O_RDONLY);
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    for (auto& entry : env_strings) putenv(entry.data());
    std::vector<char*> argv;
    for (const auto& arg : spec.argv) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  setpgid(pid, pid);

  double next_tick = 1.0;
  int status = 0;
  while (true) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    const double t = elapsed();
    const bool cancelled = cancel && cancel->load();
    if (t > spec.time_limit_s || cancelled) {
      kill(-pid, SIGTERM);
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      outcome.timed_out = !cancelled;
      outcome.cancelled = cancelled;
      outcome.signal = SIGKILL;
      outcome.wall_time_s = elapsed();
      return outcome;
    }
    if (on_tick && t >= next_tick) {
      on_tick(t);
      next_tick = t + 1.0;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  outcome.wall_time_s = elapsed();
  if (WIFEXITED(status)) {
    outcome.exit_code = WEXITSTATUS(status);
    outcome.failed_to_start = outcome.exit_code == 127;
  } else if (WIFSIGNALED(status)) {
    outcome.signal = WTERMSIG(status);
  }
  return outcome;
}

}  // namespace graincal
