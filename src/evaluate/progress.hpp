#pragma once
// Progress for long work: what runs now, evaluations done, best so far, time left.
// Thread-safe; prints to a stream (stderr by default), at most one live line every few seconds.
#include <chrono>
#include <iosfwd>
#include <map>
#include <mutex>
#include <string>

#include "core/engine.hpp"

namespace graincal {

class ProgressBoard {
 public:
  explicit ProgressBoard(std::ostream& out, double live_interval_s = 10);
  void set_plan(int planned_evaluations);
  void simulation_progress(const std::string& key, const Progress& p);
  void simulation_done(const std::string& key, const std::string& summary);
  void evaluation_done(int index, double objective, const std::string& parameters, bool is_best);
  // A batch of `total` simulations (a noise probe, a parallel prediction): `done` finished
  // after `batch_elapsed_s` seconds of the batch; prints the count and the time left at that pace.
  void batch_progress(std::size_t done, std::size_t total, double batch_elapsed_s);
  void message(const std::string& text);
  double elapsed_s() const;

 private:
  std::ostream& out_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  double live_interval_s_;
  double last_live_s_ = -1e9;
  int planned_ = 0, done_ = 0;
  double best_ = 0;
  std::string best_parameters_;
  std::map<std::string, Progress> running_;
};

}  // namespace graincal
