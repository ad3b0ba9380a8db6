#pragma once
// One interface, two implementations (LIGGGHTS and the native kernel): a Scenario and a work
// folder in, a SimulationResult or a classified Failure out.
#include <filesystem>
#include <functional>
#include <string>

#include "core/engine_capability.hpp"
#include "core/error.hpp"
#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal {

struct Progress {
  std::string phase;          // "fill", "compress"
  int stage = 0;              // Stage of the newest output row
  double simulated_time_s = 0;
  double piston_force_n = 0;
  double fraction_done = 0;   // rough, 0..1
  double wall_time_s = 0;
};
using ProgressFn = std::function<void(const Progress&)>;

class Engine {
 public:
  virtual ~Engine() = default;
  virtual std::string name() const = 0;
  virtual std::string version() const = 0;
  // A stable text that changes whenever the simulation of `scenario` would change; the
  // cache key is its hash.
  virtual std::string fingerprint(const Scenario& scenario) const = 0;
  // Whether the engine can simulate scenarios that need `capability`; an engine that does not
  // say otherwise has spheres with elastic Hertz-Mindlin contacts only.
  virtual bool supports(EngineCapability /*capability*/) const { return false; }
  virtual Expected<SimulationResult> run(const Scenario& scenario, const std::filesystem::path& work_dir,
                                         const ProgressFn& progress) const = 0;
};

}  // namespace graincal
