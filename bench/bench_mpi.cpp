// LIGGGHTS at a size that outgrows one core: a 200 mm cylinder levelled at 80 mm with spheres of
// r = 2.25-2.75 mm (sunflower's material; over 20k grains), filled once (cached under the work
// folder) and compressed, side by side in this one run, by one serial run, by one run under
// `mpirun -np 2` (the deck splits the cylinder's cross-section only: `processors * * 1`), and
// by two serial runs at once. Prints each wall time and the speed-ups: np2 over serial, and the
// throughput of two concurrent serial runs over one (2 x one run's time / the pair's time).
// A benchmark target, never a timed test.
// Usage: bench_mpi [work_dir] [repeats (default 1)]
#include <cstdio>
#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <thread>

#include "liggghts/engine.hpp"
#include "native/reference_materials.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

Scenario large_bed() {
  Scenario s;
  s.material = native::sunflower_on_steel();
  s.fill_material = s.material;
  s.sizes = {{0.00225, 0.0025, 0.00275}, {0.3, 0.4, 0.3}};
  s.apparatus = {0.2, 0.08, 0.08};
  // The lab lot's protocol (data/examples/lab_lot) at four times its force for four times
  // the area, with its quasi-static speed-ups.
  s.protocol.preload_force_n = 80;
  s.protocol.preload_speed_m_s = 10e-3 / 60;
  s.protocol.loading_speed_m_s = 10e-3 / 60;
  s.protocol.unloading_speed_m_s = 10e-3 / 60;
  s.protocol.target_force_n = 3200;
  s.protocol.end_force_n = 20;
  s.numerics.piston_speedup = 200;
  s.numerics.preload_speedup = 32;
  s.numerics.approach_speedup = 6.25;
  s.numerics.wall_time_limit_s = 3600;
  return s;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path work = fs::absolute(argc > 1 ? argv[1] : "runs/bench_mpi");
  const int repeats = argc > 2 ? std::max(1, std::atoi(argv[2])) : 1;
  const Scenario s = large_bed();
  liggghts::LiggghtsOptions serial_options{"liggghts", 1, work / "packings", {}, nullptr};
  liggghts::LiggghtsOptions np2_options = serial_options;
  np2_options.mpi_ranks = 2;
  const liggghts::LiggghtsEngine serial(serial_options), np2(np2_options);

  // The fill's cache key is its deck, whatever the ranks: fill under np2, compress it every way.
  const auto fill_start = std::chrono::steady_clock::now();
  auto fill = np2.fill(s, {});
  if (!fill) {
    std::fprintf(stderr, "LIGGGHTS fill failed: %s\n", fill.error().message.c_str());
    return 1;
  }
  std::printf("fill: %s (%.0f s, cached from now on)\n", fill->string().c_str(), seconds_since(fill_start));

  double best_serial_s = 1e300, best_np2_s = 1e300, best_pair_s = 1e300;
  std::size_t grains = 0;
  double steps = 0;
  for (int r = 1; r <= repeats; ++r) {
    const std::string tag = std::to_string(r);
    auto one = serial.run(s, work / ("serial_" + tag), {});
    if (!one) {
      std::fprintf(stderr, "serial run failed: %s\n", one.error().message.c_str());
      return 1;
    }
    grains = one->particle_count;
    steps = one->steps;
    std::printf("repeat %d: serial %.1f s (%zu grains, %.0f steps)\n", r, one->wall_time_s, grains, steps);
    best_serial_s = std::min(best_serial_s, one->wall_time_s);

    auto two_ranks = np2.run(s, work / ("np2_" + tag), {});
    if (!two_ranks) {
      std::fprintf(stderr, "mpirun -np 2 run failed: %s\n", two_ranks.error().message.c_str());
      return 1;
    }
    std::printf("repeat %d: mpirun -np 2 %.1f s\n", r, two_ranks->wall_time_s);
    best_np2_s = std::min(best_np2_s, two_ranks->wall_time_s);

    const auto pair_start = std::chrono::steady_clock::now();
    Expected<SimulationResult> a = fail(Failure::Kind::not_run, ""), b = a;
    std::thread first([&] { a = serial.run(s, work / ("pair_a_" + tag), {}); });
    b = serial.run(s, work / ("pair_b_" + tag), {});
    first.join();
    const double pair_s = seconds_since(pair_start);
    if (!a || !b) {
      std::fprintf(stderr, "concurrent serial run failed: %s\n", (!a ? a : b).error().message.c_str());
      return 1;
    }
    std::printf("repeat %d: two serial at once %.1f s (%.1f s and %.1f s)\n", r, pair_s, a->wall_time_s, b->wall_time_s);
    best_pair_s = std::min(best_pair_s, pair_s);
  }
  const double particle_steps = static_cast<double>(grains) * steps;
  std::printf("deck: %zu grains, %.0f compression steps; best of %d\n", grains, steps, repeats);
  std::printf("serial:            %8.1f s  %.3g particle-steps/s\n", best_serial_s, particle_steps / best_serial_s);
  std::printf("mpirun -np 2:      %8.1f s  %.3g particle-steps/s\n", best_np2_s, particle_steps / best_np2_s);
  std::printf("two serial at once:%8.1f s  %.3g particle-steps/s in all\n", best_pair_s, 2 * particle_steps / best_pair_s);
  std::printf("speed-up mpirun -np 2 over serial: %.3f\n", best_serial_s / best_np2_s);
  std::printf("speed-up two concurrent serial runs over one (throughput): %.3f\n", 2 * best_serial_s / best_pair_s);
  return 0;
}
