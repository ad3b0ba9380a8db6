#include "runner/launcher.hpp"

#include "runner/slurm.hpp"

namespace graincal {
namespace {

class LocalLauncher final : public Launcher {
 public:
  ProcessOutcome run(const ProcessSpec& spec, const std::function<void(double)>& on_tick,
                     const std::atomic<bool>* cancel) const override {
    return run_process(spec, on_tick, cancel);
  }
};

class SlurmLauncher final : public Launcher {
 public:
  explicit SlurmLauncher(SlurmOptions options) : options_(std::move(options)) { check_slurm_options(options_); }
  ProcessOutcome run(const ProcessSpec& spec, const std::function<void(double)>& on_tick,
                     const std::atomic<bool>* cancel) const override {
    return run_slurm(spec, options_, on_tick, cancel);
  }
  bool holds_earlier_run(const std::filesystem::path& work_dir, const std::filesystem::path& output_path) const override {
    return resumable_slurm_job(work_dir, output_path).has_value();
  }

 private:
  SlurmOptions options_;
};

}  // namespace

std::unique_ptr<Launcher> make_launcher(const ExecutorSettings& settings) {
  if (settings.kind == ExecutorSettings::Kind::slurm) return std::make_unique<SlurmLauncher>(settings.slurm);
  return std::make_unique<LocalLauncher>();
}

}  // namespace graincal
