#pragma once
// Fills shared between native runs: a run's state at the end of its fill (before the
// scenario's material is switched in) depends only on the fill's inputs (fill_key), so runs
// that differ only in the compression (the candidate material, the protocol, the speed-ups)
// start from one copy of that state and give the same bits as if each had filled itself.
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <deque>
#include <string>

#include "core/engine.hpp"
#include "core/scenario.hpp"
#include "native/simulation.hpp"

namespace graincal::native {

// Everything of an oedometer run that its fill sets.
struct FillState {
  Simulation sim;
  SimulationResult result;  // the rows written while filling
  double next_output_s = 0;
  long steps = 0;
  double particle_steps = 0;
};

// A hash of the scenario without what the fill never reads: the material (the fill uses
// fill_material), the protocol, the compression's speed-ups and VTK settings, the contact law
// switched in for the compression (plasticity, cohesion) and the frame compliance. Anything
// else (a field added later included) keeps runs apart.
std::string fill_key(const Scenario& s);

class FillCache {
 public:
  explicit FillCache(std::size_t capacity = 16) : capacity_(capacity) {}
  // The fill for `key`, made by `make` unless held; runs that need a fill another run is making
  // wait for it. At most `capacity` fills are held (the oldest goes first).
  std::shared_ptr<const FillState> get(const std::string& key, const std::function<FillState()>& make);
  int fills_made() const;
  int reuses() const;

 private:
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::condition_variable made_;
  std::map<std::string, std::shared_ptr<const FillState>> held_;
  std::deque<std::string> order_;
  std::set<std::string> in_progress_;
  int fills_made_ = 0, reuses_ = 0;
};

}  // namespace graincal::native
