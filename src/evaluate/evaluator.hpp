#pragma once
// Runs scenarios through an engine with a persistent cache: every finished simulation is
// stored under the hash of its engine fingerprint (deck text and engine version), so that a
// killed job resumes without redoing any of them. Runs up to N simulations at once.
#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "core/engine.hpp"
#include "evaluate/progress.hpp"

namespace graincal {

struct SimulationOutcome {
  std::string key;
  Expected<SimulationResult> result;
  bool from_cache = false;
};

inline constexpr int kDefaultRunRetries = 1;

class Evaluator {
 public:
  // A run that crashed or timed out is tried `retries` more times before it counts as failed.
  // A run folder that cannot take files (core/run_folder.hpp) throws RunFolderError out of
  // run_all once the runs under way have ended.
  Evaluator(const Engine& engine, std::filesystem::path run_dir, int parallel_runs, ProgressBoard* board = nullptr,
            int retries = kDefaultRunRetries);
  std::vector<SimulationOutcome> run_all(const std::vector<Scenario>& scenarios);
  std::string key_of(const Scenario& scenario) const;
  std::filesystem::path folder_of(const std::string& key) const { return run_dir_ / "sims" / key; }
  int simulations_run() const { return simulations_run_; }
  int cache_hits() const { return cache_hits_; }
  const Engine& engine() const { return engine_; }

 private:
  SimulationOutcome run_one(const Scenario& scenario);
  void stop_if_unwritable(const std::filesystem::path& dir) const;  // throws RunFolderError
  const Engine& engine_;
  std::filesystem::path run_dir_;
  int parallel_runs_;
  ProgressBoard* board_;
  int retries_;
  std::atomic<int> simulations_run_{0}, cache_hits_{0};
  // One lock per cache key: a batch may hold the same scenario twice (a clamped difference
  // step, a repeated point); the second waits and reads the cache instead of running the
  // same deck in the same folder at once (which once garbled a series file).
  std::mutex key_locks_mutex_;
  std::map<std::string, std::mutex> key_locks_;
  std::mutex& key_lock(const std::string& key);
};

}  // namespace graincal
