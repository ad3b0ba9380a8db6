// Throughput of the native kernel on the sunflower oedometer: 100 mm cylinder, about 1000
// spheres r = 3.5-4.5 mm, G = 11 MPa, nu = 0.4, rho = 759 kg/m3
// (native::sunflower_benchmark_scenario). Runs the same test with the plain pair loop, the
// batched pair kernel on one thread, and the batched kernel on two threads, interleaved in
// one run; prints particle-steps per second, the best of each, their ratios, and whether the
// three runs gave the same curve (they must: the kernels differ in speed, not in bits).
// With a LIGGGHTS packing dump (bench_engines caches one under its work folder) it compresses
// that packing as bench_engines does, without the fill.
// Usage: bench_native_oedometer [target_force_n] [packing.dump] [repeats (default 2)] [only]
// (only: 0, 1 or 2 runs that variant alone, e.g. under perf)
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <optional>

#include "contact_law_ceiling.hpp"
#include "native/oedometer.hpp"
#include "native/reference_materials.hpp"

using namespace graincal;

namespace {

// FNV-1a of the piston curve's bits: equal runs print equal numbers (compare across builds).
std::uint64_t curve_fingerprint(const TimeSeries& series) {
  std::uint64_t h = 1469598103934665603ull;
  for (const auto* column : {&series.piston_force_n, &series.piston_z_m})
    for (double value : *column) {
      std::uint64_t bits;
      std::memcpy(&bits, &value, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
  return h;
}

}  // namespace

int main(int argc, char** argv) {
  const Scenario s = native::sunflower_benchmark_scenario(argc > 1 ? std::atof(argv[1]) : 500);
  const std::optional<std::vector<native::Sphere>> packing =
      argc > 2 ? std::optional(native::read_liggghts_dump(argv[2])) : std::nullopt;
  const int repeats = argc > 3 ? std::max(1, std::atoi(argv[3])) : 2;
  struct Variant {
    const char* name;
    native::KernelOptions kernel;
    double best = 0;
  };
  Variant variants[] = {{"plain pair loop", {1, true}}, {"batched, 1 thread", {1, false}},
                        {"batched, 2 threads", {2, false}}};
  const int only = argc > 4 ? std::atoi(argv[4]) : -1;
  std::optional<TimeSeries> first;
  bool same = true;
  std::printf("%-20s %6s %10s %10s %10s %16s %17s\n", "kernel", "repeat", "particles", "steps", "wall_s",
              "particle-steps/s", "curve");
  for (int r = 1; r <= repeats; ++r)
    for (Variant& v : variants) {
      if (only >= 0 && &v != &variants[only]) continue;
      native::Progress last;
      const auto progress = [&](const native::Progress& p) { last = p; };
      const SimulationResult res =
          packing ? native::run_oedometer_from_packing(s, *packing, {}, progress,
                                                       native::PackingSettle::like_liggghts_deck, v.kernel)
                  : native::run_oedometer(s, {}, progress, v.kernel);
      const double rate = last.particle_steps / res.wall_time_s;
      std::printf("%-20s %6d %10zu %10.0f %10.2f %16.3g  %016llx\n", v.name, r, res.particle_count, res.steps,
                  res.wall_time_s, rate, static_cast<unsigned long long>(curve_fingerprint(res.series)));
      v.best = std::max(v.best, rate);
      if (!first) first = res.series;
      same = same && first->piston_force_n == res.series.piston_force_n && first->piston_z_m == res.series.piston_z_m;
    }
  std::printf("best of %d: plain %.3g, batched %.3g, batched 2 threads %.3g particle-steps/s\n", repeats,
              variants[0].best, variants[1].best, variants[2].best);
  std::printf("ratio batched / plain: %.3f\n", variants[1].best / variants[0].best);
  std::printf("ratio 2 threads / 1 thread: %.3f\n", variants[2].best / variants[1].best);
  if (packing)
    bench::print_contact_law_ceiling(
        bench::measure_contact_law_ceiling(s, *packing, native::kNativeSkinRadiusFraction * s.sizes.min_radius_m()),
        variants[1].best);
  std::printf("same piston curve in every run (bit for bit): %s\n", same ? "yes" : "NO");
  return same ? 0 : 1;
}
