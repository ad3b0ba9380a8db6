// What sharing fills saves the native engine on a lab's test: the bundled lab lot
// (data/examples/lab_lot: 100 mm cylinder levelled at 80 mm, about 1385 sunflower grains), two
// packing seeds x four candidates of a fit (G and mu_s), run one after another each filling
// itself, then through one FillCache (two fills for the eight runs), side by side in this one
// run. Prints both wall times, their ratio, and whether every curve came out bit for bit the
// same (it must). A benchmark target, never a timed test.
// Usage: bench_native_fills [job.toml (default: the lab lot)]
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "io/config.hpp"
#include "native/fill_cache.hpp"
#include "native/oedometer.hpp"

using namespace graincal;

int main(int argc, char** argv) {
  const std::filesystem::path job_file =
      argc > 1 ? argv[1] : std::filesystem::path(GRAINCAL_SOURCE_DIR) / "data/examples/lab_lot/job.toml";
  const CalibrationJob job = load_job_file(job_file);
  std::vector<Scenario> runs;
  for (std::uint32_t seed : {1u, 2u})
    for (const auto& [g, mu] : {std::pair{11e6, 0.6}, {15e6, 0.45}, {8e6, 0.3}, {20e6, 0.8}}) {
      Scenario s = job.tests.front().scenario;
      s.packing_seed = seed;
      s.material.particle.shear_modulus_pa = g;
      s.material.particle_particle.static_friction = mu;
      runs.push_back(s);
    }
  const auto time_all = [&](native::FillCache* fills, std::vector<SimulationResult>& out) {
    const auto t0 = std::chrono::steady_clock::now();
    for (const auto& s : runs) out.push_back(native::run_oedometer(s, {}, {}, {}, fills));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  std::vector<SimulationResult> alone, shared;
  const double alone_s = time_all(nullptr, alone);
  native::FillCache fills;
  const double shared_s = time_all(&fills, shared);
  bool same = true;
  for (std::size_t k = 0; k < runs.size(); ++k)
    same = same && alone[k].series.piston_force_n == shared[k].series.piston_force_n &&
           alone[k].series.piston_z_m == shared[k].series.piston_z_m;
  std::printf("%zu runs (%zu grains): each filling itself %.1f s; sharing fills %.1f s (%d fills)\n", runs.size(),
              alone.front().particle_count, alone_s, shared_s, fills.fills_made());
  std::printf("speed-up from shared fills: %.2f\n", alone_s / shared_s);
  std::printf("curves bit for bit the same: %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}
