#pragma once
// A batch of independent simulations of a study, parallel_runs at once, each kept in its own
// folder: test.json holds its key (what was simulated, with the engine), result.json its
// result. A run whose folder holds its key and a result the study accepts is read back, not
// run again, so a killed study resumes where it stopped.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace graincal {

struct KeptRun {
  std::filesystem::path folder;
  std::string key;
  bool ok = false;
  bool reused = false;
  std::string error;  // why the run failed
};

struct KeptRunHooks {
  // Takes a finished run's result (read back or just made); false or a throw: not usable (a
  // read-back run is then run again; a new one counts as failed with the exception's text).
  std::function<bool(std::size_t, const nlohmann::json&)> accept;
  // Simulates run i in its folder and returns its result; std::runtime_error: the run failed
  // (reported, the batch goes on); ConfigError: the batch stops, rethrown once the other
  // workers are done.
  std::function<nlohmann::json(std::size_t)> simulate;
  // Called once per run when it is done (read back, run or failed), under a lock.
  std::function<void(std::size_t)> finished;
};

void run_kept(std::vector<KeptRun>& runs, int parallel_runs, const KeptRunHooks& hooks);

// The progress of a batch for its progress lines: runs done, time since the batch began, and
// about how long the runs still to simulate will take (the pace of those simulated so far,
// parallel_runs at once; until parallel_runs have finished, each finish stands for a whole
// round).
class KeptRunTally {
 public:
  KeptRunTally(std::size_t runs, int parallel_runs);
  void finished(const KeptRun& run);  // from KeptRunHooks::finished
  std::size_t done() const { return done_; }
  double elapsed_s() const;
  double left_s() const;

 private:
  std::chrono::steady_clock::time_point start_;
  std::size_t done_ = 0, simulated_ = 0, to_simulate_ = 0;
  std::size_t parallel_ = 1;
};

}  // namespace graincal
