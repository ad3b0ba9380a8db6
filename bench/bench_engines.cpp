// LIGGGHTS against the native kernel on the sunflower oedometer
// (native::sunflower_benchmark_scenario): 100 mm cylinder, about 1000 spheres
// r = 3.5-4.5 mm, G = 11 MPa, nu = 0.4, rho = 759 kg/m3. One LIGGGHTS fill (cached under the
// work folder) is compressed, side by side in this one run, by LIGGGHTS serial, by the native
// kernel (one core, then two threads; PackingSettle::like_liggghts_deck, so both do the same
// work), and by LIGGGHTS under mpirun -np 2. Prints particle-steps per second of each
// compression, the ratios, and the native step's ceiling on this CPU (its contact law alone in
// a tight loop, contact_law_ceiling.hpp). A benchmark target, never a timed test.
// The three runs are repeated, interleaved, and each engine's best rate is kept: on a shared
// machine one run of the same deck can vary by 40 %.
// Usage: bench_engines [work_dir] [target_force_n] [repeats (default 3)]
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <string>
#include <filesystem>

#include "contact_law_ceiling.hpp"
#include "liggghts/deck_writer.hpp"
#include "liggghts/engine.hpp"
#include "native/oedometer.hpp"
#include "native/reference_materials.hpp"

using namespace graincal;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const fs::path work = fs::absolute(argc > 1 ? argv[1] : "runs/bench_engines");
  const Scenario s = native::sunflower_benchmark_scenario(argc > 2 ? std::atof(argv[2]) : 500);

  liggghts::LiggghtsOptions serial{"liggghts", 1, work / "packings", {}, nullptr};
  const liggghts::LiggghtsEngine ligg(serial);
  auto fill = ligg.fill(s, {});
  if (!fill) {
    std::fprintf(stderr, "LIGGGHTS fill failed: %s\n", fill.error().message.c_str());
    return 1;
  }
  const auto packing = native::read_liggghts_dump(*fill / liggghts::kPackingDump);
  std::printf("packing: %zu spheres from %s\n", packing.size(), fill->string().c_str());

  // LIGGGHTS particle-steps: compression steps times grains, over the process's wall time
  // (start-up and reading the packing included, as a calibration pays them).
  const auto rate = [](const SimulationResult& r) { return r.steps * static_cast<double>(r.particle_count) / r.wall_time_s; };
  const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 3;
  liggghts::LiggghtsOptions two = serial;
  two.mpi_ranks = 2;
  const liggghts::LiggghtsEngine ligg2(two);
  double best_serial = 0, best_native = 0, best_native2 = 0, best_np2 = 0;
  std::printf("%-22s %6s %10s %10s %10s %16s\n", "engine", "repeat", "grains", "steps", "wall_s", "particle-steps/s");
  const auto row = [](const char* name, int r, std::size_t grains, double steps, double wall, double rate_) {
    std::printf("%-22s %6d %10zu %10.0f %10.2f %16.3g\n", name, r, grains, steps, wall, rate_);
  };
  for (int r = 1; r <= repeats; ++r) {
    const std::string tag = std::to_string(r);
    auto l1 = ligg.run(s, work / ("liggghts_np1_" + tag), {});
    if (!l1) {
      std::fprintf(stderr, "LIGGGHTS serial failed: %s\n", l1.error().message.c_str());
      return 1;
    }
    row("liggghts serial", r, l1->particle_count, l1->steps, l1->wall_time_s, rate(*l1));
    best_serial = std::max(best_serial, rate(*l1));
    native::Progress last;
    const SimulationResult nr = native::run_oedometer_from_packing(
        s, packing, {}, [&](const native::Progress& p) { last = p; }, native::PackingSettle::like_liggghts_deck);
    const double native_rate = last.particle_steps / nr.wall_time_s;
    row("native (1 core)", r, nr.particle_count, nr.steps, nr.wall_time_s, native_rate);
    best_native = std::max(best_native, native_rate);
    const SimulationResult nr2 = native::run_oedometer_from_packing(
        s, packing, {}, [&](const native::Progress& p) { last = p; }, native::PackingSettle::like_liggghts_deck,
        native::KernelOptions{2, false});
    const double native2_rate = last.particle_steps / nr2.wall_time_s;
    row("native (2 threads)", r, nr2.particle_count, nr2.steps, nr2.wall_time_s, native2_rate);
    best_native2 = std::max(best_native2, native2_rate);
    auto l2 = ligg2.run(s, work / ("liggghts_np2_" + tag), {});
    if (l2) {
      row("liggghts mpirun -np 2", r, l2->particle_count, l2->steps, l2->wall_time_s, rate(*l2));
      best_np2 = std::max(best_np2, rate(*l2));
    } else {
      std::printf("liggghts mpirun -np 2 failed: %s\n", l2.error().message.c_str());
    }
  }
  std::printf("best of %d: liggghts serial %.3g, native %.3g, native 2 threads %.3g, liggghts np2 %.3g "
              "particle-steps/s\n",
              repeats, best_serial, best_native, best_native2, best_np2);
  std::printf("ratio native / liggghts serial: %.3f\n", best_native / best_serial);
  std::printf("ratio native 2 threads / liggghts serial: %.3f\n", best_native2 / best_serial);
  if (best_np2 > 0) {
    std::printf("ratio liggghts np2 / serial: %.3f\n", best_np2 / best_serial);
    std::printf("ratio native 2 threads / liggghts np2: %.3f\n", best_native2 / best_np2);
  }
  bench::print_contact_law_ceiling(
      bench::measure_contact_law_ceiling(s, packing, native::kNativeSkinRadiusFraction * s.sizes.min_radius_m()),
      best_native);
  return 0;
}
