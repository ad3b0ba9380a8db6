// The dryer channel at full size on LIGGGHTS (data/examples/dryer/job.toml with engine
// liggghts: 50 mm channel, two baffles, about 1000-1170 wheat grains of fix multisphere, 1 s of
// warm-up and 2 s measured), the diagonal of the paper's grid (wall = particle friction 0.1,
// 0.5, 0.9; about 2.5 min a case, two at once): the bookkeeping that must hold whatever the
// flow does (the window's momentum balance, the two mass flows, the weight on the steel wall
// and the baffles only), a pour that filled the period, and the paper's two trends along the
// diagonal, which the 27-case table shows on both engines (docs/results.md): the mass flow
// falls as the particle friction rises, and dead zones grow with the wall friction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/dryer_job.hpp"
#include "study/dryer_sweep.hpp"

using namespace graincal;

TEST(DryerLiggghtsFullSize, TheDiagonalBalancesItsMomentumAndShowsThePapersTrends) {
  DryerJob job = load_dryer_job(std::filesystem::path(GRAINCAL_SOURCE_DIR) / "data" / "examples" / "dryer" / "job.toml");
  job.engine = "liggghts";
  job.run_dir = std::filesystem::temp_directory_path() / "graincal_dryer_liggghts_full_size";
  // Only the diagonal: a sweep runs the whole grid, so three one-case sweeps.
  std::vector<DryerResult> diagonal;
  for (double friction : {0.1, 0.5, 0.9}) {
    DryerJob one = job;
    one.wall_frictions = {friction};
    one.particle_frictions = {friction};
    one.parallel_runs = 1;
    const DryerSweep sweep = run_dryer_sweep(one, [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
    std::printf("%s", format_dryer_sweep(sweep).c_str());
    ASSERT_EQ(sweep.failed, 0u) << sweep.cases[0].run.error;
    diagonal.push_back(sweep.cases[0].result);
  }
  const DryerTest& t = job.base;
  const double target = t.flow.fill_solid_fraction * t.channel.width_m * t.channel.depth_m * t.channel.height_m() / t.grain.volume_m3();
  for (const DryerResult& r : diagonal) {
    // The per-step mean forces against velocity Verlet's half kicks and six-digit output
    // (tests/unit/test_liggghts_dryer.cpp): 1e-4 of the weight.
    const double walls = r.steel_wall_force_z_n + r.baffle_force_z_n + r.smooth_wall_force_z_n;
    EXPECT_NEAR(walls - r.weight_n, r.momentum_change_z_kg_m_s / r.window_s, 1e-4 * r.weight_n);
    // As the native full-size test: counting misses less than a period per grain.
    const double storable = static_cast<double>(r.grain_count) * r.grain_mass_kg / r.window_s;
    EXPECT_NEAR(r.mass_flow_counted_kg_s, r.mass_flow_kg_s, storable + 0.03 * std::fabs(r.mass_flow_kg_s));
    EXPECT_EQ(r.smooth_wall_force_z_n, 0);
    EXPECT_GT(r.steel_wall_force_z_n + r.baffle_force_z_n, 0.9 * r.weight_n);
    // The pour fills the period to its top at random loose packing: 0.78-0.91 of the grains
    // at the fill fraction in the 27-case table.
    EXPECT_GT(static_cast<double>(r.grain_count), 0.7 * target);
    EXPECT_LE(static_cast<double>(r.grain_count), target);
  }
  // The trends are many times the two pours' scatter of 5-10 % in mass flow (native, docs/decisions/0018-dryer-channel.md):
  // 503, 349, 280 g/s and 2.1, 9.2, 10.8 % dead zones in the table.
  EXPECT_GT(diagonal[0].mass_flow_kg_s, 1.2 * diagonal[1].mass_flow_kg_s);
  EXPECT_GT(diagonal[1].mass_flow_kg_s, 1.1 * diagonal[2].mass_flow_kg_s);
  EXPECT_LT(diagonal[0].dead_zone_fraction + 0.03, diagonal[1].dead_zone_fraction);
  EXPECT_LE(diagonal[1].dead_zone_fraction, diagonal[2].dead_zone_fraction + 0.01);
}
