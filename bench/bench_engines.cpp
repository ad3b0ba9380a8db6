// LIGGGHTS against the native kernel on the sunflower oedometer of
// /work/shared/notes/liggghts-3.8-debian.md: 100 mm cylinder, about 1000 spheres
// r = 3.5-4.5 mm, G = 11 MPa, nu = 0.4, rho = 759 kg/m3. One LIGGGHTS fill (cached under the
// work folder) is compressed, side by side in this one run, by LIGGGHTS serial, by the native
// kernel (one core; PackingSettle::like_liggghts_deck, so both do the same work), and by
// LIGGGHTS under mpirun -np 2. Prints particle-steps per second of each compression and the
// ratios. A benchmark target, never a timed test.
// Usage: bench_engines [work_dir] [target_force_n]
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "liggghts/deck_writer.hpp"
#include "liggghts/engine.hpp"
#include "native/oedometer.hpp"
#include "native/reference_materials.hpp"

using namespace graincal;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  const fs::path work = fs::absolute(argc > 1 ? argv[1] : "runs/bench_engines");
  const Scenario s = native::sunflower_benchmark_scenario(argc > 2 ? std::atof(argv[2]) : 500);

  liggghts::LiggghtsOptions serial{"liggghts", 1, work / "packings"};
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
  auto l1 = ligg.run(s, work / "liggghts_np1", {});
  if (!l1) {
    std::fprintf(stderr, "LIGGGHTS serial failed: %s\n", l1.error().message.c_str());
    return 1;
  }
  native::Progress last;
  const SimulationResult nr = native::run_oedometer_from_packing(
      s, packing, {}, [&](const native::Progress& p) { last = p; }, native::PackingSettle::like_liggghts_deck);
  const double native_rate = last.particle_steps / nr.wall_time_s;
  liggghts::LiggghtsOptions two = serial;
  two.mpi_ranks = 2;
  auto l2 = liggghts::LiggghtsEngine(two).run(s, work / "liggghts_np2", {});

  std::printf("%-22s %10s %10s %10s %16s\n", "engine", "grains", "steps", "wall_s", "particle-steps/s");
  std::printf("%-22s %10zu %10.0f %10.2f %16.3g\n", "liggghts serial", l1->particle_count, l1->steps, l1->wall_time_s,
              rate(*l1));
  std::printf("%-22s %10zu %10.0f %10.2f %16.3g\n", "native (1 core)", nr.particle_count, nr.steps, nr.wall_time_s,
              native_rate);
  if (l2)
    std::printf("%-22s %10zu %10.0f %10.2f %16.3g\n", "liggghts mpirun -np 2", l2->particle_count, l2->steps,
                l2->wall_time_s, rate(*l2));
  else
    std::printf("liggghts mpirun -np 2 failed: %s\n", l2.error().message.c_str());
  std::printf("ratio native / liggghts serial: %.3f\n", native_rate / rate(*l1));
  if (l2) std::printf("ratio liggghts np2 / serial: %.3f\n", rate(*l2) / rate(*l1));
  return 0;
}
