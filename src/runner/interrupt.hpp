#pragma once
// The user's Ctrl-C. Without a handler, SIGINT ends graincal and its local runs end with it
// (PR_SET_PDEATHSIG, runner/process.cpp), but Slurm jobs would run on; with it, graincal's own
// jobs are scancelled first.
#include <atomic>

namespace graincal {

// Set on the first SIGINT or SIGTERM; the engines pass it to their launcher as `cancel`.
const std::atomic<bool>* interrupt_flag();

// Installs the handler (once; later calls do nothing). On the first signal: the flag is set
// (no launcher submits after it), this process's Slurm jobs are scancelled (after the sbatch
// calls under way return, at most grace_s) and the process exits with 128 + the signal, before
// the runs cut short are scored. Its local runs end with it. A second signal exits at once.
void install_interrupt_handler(double grace_s = 10);

}  // namespace graincal
