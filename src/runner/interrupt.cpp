#include "runner/interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <mutex>
#include <thread>

#include "runner/slurm.hpp"

namespace graincal {
namespace {

std::atomic<bool> interrupted{false};
int wake_fds[2] = {-1, -1};

// Async-signal-safe only: an atomic store and write(2); the watcher thread does the rest.
void on_signal(int sig) {
  if (interrupted.exchange(true)) _exit(128 + sig);
  const unsigned char byte = static_cast<unsigned char>(sig);
  [[maybe_unused]] const auto written = write(wake_fds[1], &byte, 1);
}

void watch(double grace_s) {
  unsigned char sig = 0;
  while (read(wake_fds[0], &sig, 1) != 1) {
  }
  std::fprintf(stderr, "\ninterrupted: cancelling %zu Slurm job(s) of this run (again to quit at once)\n",
               slurm_jobs_in_flight());
  // The flag stops new submissions; the sbatch calls under way are waited for, so that no job
  // escapes. Then exit at once: the runs cut short must not be scored or journalled.
  cancel_slurm_jobs_in_flight(grace_s);
  _exit(128 + sig);
}

}  // namespace

const std::atomic<bool>* interrupt_flag() { return &interrupted; }

void install_interrupt_handler(double grace_s) {
  static std::once_flag once;
  std::call_once(once, [grace_s] {
    if (pipe(wake_fds) != 0) return;  // no handler: Ctrl-C ends graincal as before
    std::thread(watch, grace_s).detach();
    struct sigaction action {};
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
  });
}

}  // namespace graincal
