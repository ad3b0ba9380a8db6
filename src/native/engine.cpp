#include "native/engine.hpp"

#include <cmath>

#include "core/scenario_json.hpp"
#include "core/version.hpp"
#include "native/chamber.hpp"
#include "native/oedometer.hpp"

namespace graincal::native {

namespace {

// Bump whenever the kernel's results change for the same scenario, to invalidate caches.
// 5: contact plasticity and cohesion run (they were refused). 6: clumps run (they were
// refused, and a refusal is remembered as a failed run); sphere scenarios keep 5, their
// results unchanged bit for bit.
constexpr const char* kGeneration = "graincal-native-6";
// Chamber tests: the REV study's kernel (study/rev_study.cpp's "native graincal-chamber-1").
const char* generation_of(const Scenario& scenario) {
  if (scenario.apparatus.is_chamber()) return "graincal-native-chamber-1";
  return scenario.sizes.clumps() ? kGeneration : "graincal-native-5";
}

}  // namespace

std::string NativeEngine::version() const { return std::string(kGeneration) + " (" + graincal_git_commit() + ")"; }

std::string NativeEngine::fingerprint(const Scenario& scenario) const {
  return std::string(generation_of(scenario)) + "\n" + to_json(scenario).dump();
}

Expected<SimulationResult> NativeEngine::run(const Scenario& scenario, const std::filesystem::path& work_dir,
                                             const graincal::ProgressFn& progress) const {
  const auto adapt = [&](const native::Progress& p) {
    if (!progress) return;
    graincal::Progress q;
    q.phase = p.stage == Stage::fill ? "fill" : "compress";
    q.stage = static_cast<int>(p.stage);
    q.simulated_time_s = p.time_s;
    q.piston_force_n = p.piston_force_n;
    q.wall_time_s = p.wall_time_s;
    q.fraction_done = p.stage < Stage::loading ? 0.05
                      : p.stage == Stage::loading ? 0.05 + 0.85 * std::min(1.0, p.piston_force_n / scenario.protocol.target_force_n)
                                                  : 0.95;
    progress(q);
  };
  try {
    SimulationResult r = scenario.apparatus.is_chamber()
                             ? simulation_result_of(run_chamber(chamber_test_of(scenario), work_dir, adapt, kernel_), scenario)
                             : run_oedometer(scenario, work_dir, adapt, kernel_, &fills_);
    for (double f : r.series.piston_force_n)
      if (!std::isfinite(f)) return fail(Failure::Kind::nan, "NaN in the native kernel's piston force");
    r.engine = name();
    r.engine_version = version();
    return r;
  } catch (const std::exception& e) {
    return fail(Failure::Kind::engine_error, std::string("native kernel: ") + e.what());
  }
}

}  // namespace graincal::native
