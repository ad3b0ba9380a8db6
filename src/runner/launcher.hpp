#pragma once
// The seam between an engine and where its runs go: the local pool's subprocess
// (run_process) or a Slurm batch job (run_slurm). Knows nothing of LIGGGHTS.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>

#include "core/executor.hpp"
#include "runner/process.hpp"

namespace graincal {

class Launcher {
 public:
  virtual ~Launcher() = default;
  // run_process's contract: blocks until the run ends; on_tick about once a second.
  virtual ProcessOutcome run(const ProcessSpec& spec, const std::function<void(double elapsed_s)>& on_tick,
                             const std::atomic<bool>* cancel) const = 0;
  // work_dir holds a run of an earlier session that run() will pick up instead of starting it
  // again (a Slurm job still queued or running, or finished with its output there): the
  // caller must leave that folder's inputs and outputs as they are.
  virtual bool holds_earlier_run(const std::filesystem::path& /*work_dir*/,
                                 const std::filesystem::path& /*output_path*/) const {
    return false;
  }
};

// The launcher of `settings`: local runs as subprocesses, slurm runs as batch jobs with its
// options (a bad one throws ConfigError here, before any run, not in each run).
std::unique_ptr<Launcher> make_launcher(const ExecutorSettings& settings);

}  // namespace graincal
