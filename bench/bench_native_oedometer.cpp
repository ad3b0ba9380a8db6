// Throughput of the native kernel on the sunflower oedometer: 100 mm cylinder, about 1000
// spheres r = 3.5-4.5 mm, G = 11 MPa, nu = 0.4, rho = 759 kg/m3
// (native::sunflower_benchmark_scenario). Prints particle-steps per second, serial.
// Usage: bench_native_oedometer [target_force_n]
#include <cstdio>
#include <cstdlib>

#include "native/oedometer.hpp"
#include "native/reference_materials.hpp"

using namespace graincal;

int main(int argc, char** argv) {
  const Scenario s = native::sunflower_benchmark_scenario(argc > 1 ? std::atof(argv[1]) : 500);
  native::Progress last;
  const SimulationResult r = native::run_oedometer(s, {}, [&](const native::Progress& p) { last = p; });
  std::printf("particles %zu, steps %.0f, dt %.3g s, simulated %.3f s, wall %.2f s\n",
              r.particle_count, r.steps, r.timestep_s, last.time_s, r.wall_time_s);
  std::printf("fill porosity %.3f, bed %.1f mm, max overlap/r %.4f, mean overlap/r at peak %.4f\n",
              r.fill_porosity, 1e3 * r.bed_height_after_fill_m, r.max_overlap_ratio, r.mean_overlap_ratio);
  std::printf("native particle-steps/s: %.3g\n", last.particle_steps / r.wall_time_s);
  return 0;
}
