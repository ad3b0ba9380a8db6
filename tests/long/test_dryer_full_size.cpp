// The dryer sweep at full size (data/examples/dryer/job.toml: the paper's 27 friction cases on a
// 50 mm channel with two baffles, about 1100 wheat grains, 1 s of warm-up and 2 s measured; native
// kernel, about 26 minutes on 2 cores) against bookkeeping that must hold whatever the flow does:
// every window's momentum balance (the walls' impulse minus the weight's equals the change of
// momentum, to rounding), the two mass flows (momentum and counting) apart by no more than what
// the grains inside the period can store, and the weight carried by the steel wall and the
// baffles, never by the frictionless walls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/dryer_job.hpp"
#include "study/dryer_sweep.hpp"

using namespace graincal;

TEST(DryerFullSize, EveryCaseBalancesItsMomentumAndItsTwoMassFlows) {
  DryerJob job = load_dryer_job(std::filesystem::path(GRAINCAL_SOURCE_DIR) / "data" / "examples" / "dryer" / "job.toml");
  job.run_dir = std::filesystem::temp_directory_path() / "graincal_dryer_full_size";
  const DryerSweep sweep = run_dryer_sweep(job, [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
  std::printf("%s", format_dryer_sweep(sweep).c_str());
  ASSERT_EQ(sweep.failed, 0u);
  ASSERT_EQ(sweep.cases.size(), 27u);
  for (const DryerCase& c : sweep.cases) {
    const DryerResult& r = c.result;
    // Velocity Verlet's trapezoid of the wall forces; the pair forces cancel to rounding.
    const double walls = r.steel_wall_force_z_n + r.baffle_force_z_n + r.smooth_wall_force_z_n;
    EXPECT_NEAR((walls - r.weight_n) * r.window_s, r.momentum_change_z_kg_m_s, 1e-9 * r.weight_n * r.window_s)
        << c.run.folder;
    // Counting misses less than one period per grain (each grain's last level against where
    // it is); the momentum's samples every 10 ms add a few per cent at most.
    const double storable = static_cast<double>(r.grain_count) * r.grain_mass_kg / r.window_s;
    EXPECT_NEAR(r.mass_flow_counted_kg_s, r.mass_flow_kg_s, storable + 0.03 * std::fabs(r.mass_flow_kg_s)) << c.run.folder;
    EXPECT_LT(std::fabs(r.smooth_wall_force_z_n), 0.05 * r.weight_n) << c.run.folder;
    EXPECT_GT(r.steel_wall_force_z_n + r.baffle_force_z_n, 0.9 * r.weight_n) << c.run.folder;
  }
}
