#pragma once
// The oedometer test on the native kernel, the same protocol as the LIGGGHTS deck:
// fill (random non-overlapping insertion, settle), level to fill_height, settle, switch to
// the candidate material, then piston approach/preload, loading and unloading.
#include <filesystem>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal::native {

struct Sphere {
  double x_m = 0, y_m = 0, z_m = 0, radius_m = 0;
  long body_id = 0;  // the clump it is a member of (LIGGGHTS mol); 0: a free sphere
};

struct Progress {
  Stage stage = Stage::fill;
  double time_s = 0;          // simulated
  double steps = 0;
  double particle_steps = 0;  // sum over steps of the particle count (throughput)
  double wall_time_s = 0;
  double piston_force_n = 0;
  std::size_t particle_count = 0;
};

using ProgressFn = std::function<void(const Progress&)>;

// The pair list's skin as a fraction of the smallest contact radius (a clump's member's): few
// rebuilds while grains fall, a short list when packed.
inline constexpr double kNativeSkinRadiusFraction = 0.4;

// How the kernel computes, never what: every choice gives the same bits.
struct KernelOptions {
  int threads = 1;               // of the pair forces (OpenMP)
  bool plain_pair_loop = false;  // the plain pair loop instead of the batched passes (baseline)
};

class FillCache;

// work_dir: VTK frames go to work_dir/vtk (particles_NNNN.vtp, geometry_NNNN.vtp,
// particles.pvd) at each stage change; empty path: no files. With `fills`, a fill another run
// made with the same inputs is reused (native/fill_cache.hpp: the same bits either way).
SimulationResult run_oedometer(const Scenario& s, const std::filesystem::path& work_dir,
                               const ProgressFn& on_progress = {}, const KernelOptions& kernel = {},
                               FillCache* fills = nullptr);

// How run_oedometer_from_packing prepares a given packing before the piston comes in.
enum class PackingSettle {
  // Settle with s.fill_material for 0.1 to 1 x fill.settle_time_s (stops early below the
  // kinetic-energy threshold), then switch to s.material.
  fill_material,
  // What the LIGGGHTS compression deck does with packing.data: switch to s.material at once,
  // settle exactly kCompressionSettleTime_s (no early stop) and start the piston half the
  // smallest radius above the packing's top grain, so that both engines compress the same
  // packing the same way.
  like_liggghts_deck,
};

// Starts from a given packing (e.g. read_liggghts_dump), settles it as `settle` says, then
// compresses as run_oedometer does.
SimulationResult run_oedometer_from_packing(const Scenario& s, const std::vector<Sphere>& packing,
                                            const std::filesystem::path& work_dir,
                                            const ProgressFn& on_progress = {},
                                            PackingSettle settle = PackingSettle::fill_material,
                                            const KernelOptions& kernel = {});

// Draws a grain's size class: number fractions from mass fractions, n_k ~ w_k / r_k^3 (same
// density; a clump has its class's sphere volume). The pours of every native apparatus use it.
std::discrete_distribution<std::size_t> size_class_picker(const SizeDistribution& sd);

// The random non-overlapping packing run_oedometer starts from (before settling).
std::vector<Sphere> insert_random_packing(const Scenario& s);

// Reads the last snapshot of a LIGGGHTS `dump custom ... id type x y z radius` file (any
// column order; the ITEM: ATOMS header names the columns; a `mol` column gives each sphere its
// clump, Sphere::body_id). Throws ConfigError.
std::vector<Sphere> read_liggghts_dump(const std::filesystem::path& file);

}  // namespace graincal::native
