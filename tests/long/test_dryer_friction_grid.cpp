// The dryer paper's friction grid (data/examples/sweep/dryer_friction_grid.toml: 27 points x 2
// packing seeds, native engine, CI scale; about a minute on one core), checked against
// Janssen's silo theory on the base/piston force ratio.
#include <gtest/gtest.h>

#include "../common/study.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "evaluate/engines.hpp"
#include "study/sensitivity_study.hpp"
#include "io/config.hpp"

using namespace graincal;
namespace fs = std::filesystem;

TEST(DryerFrictionGrid, BaseShareFollowsJanssen) {
  const CalibrationJob job = load_job_file(fs::path(GRAINCAL_SOURCE_DIR) / "data/examples/sweep/dryer_friction_grid.toml");
  const SensitivityReport r = study_test::run_example_study("data/examples/sweep/dryer_friction_grid.toml",
                                                            "graincal_dryer_grid", /*parallel_runs=*/1);
  ASSERT_TRUE(r.grid.has_value());
  ASSERT_EQ(r.points.size(), 27u);
  std::size_t ratio = 0, k_col = 0;
  for (std::size_t j = 0; j < r.columns.size(); ++j) {
    if (r.columns[j].name == "base_piston_ratio_at_peak") ratio = j;
    if (r.columns[j].name == "lateral_ratio_k") k_col = j;
  }
  const double h_over_d = job.tests[0].scenario.apparatus.fill_height_m / job.tests[0].scenario.apparatus.diameter_m;
  for (const auto& p : r.points) {
    ASSERT_FALSE(p.failed);
    // Janssen (1895) with fully mobilised wall friction mu_w and lateral ratio K: the base
    // carries exp(-4 mu_w K H / D) of the piston force. Partly mobilised friction (the bed
    // moves little near the base) only raises the base share, so the simulation must lie at
    // or above it; 0.05 allows twice the seed scatter of the ratio (measured median std 0.019).
    const double janssen = std::exp(-4 * p.physical[0] * p.mean[k_col] * h_over_d);
    EXPECT_GE(p.mean[ratio], janssen - 0.05) << "mu_w " << p.physical[0] << " mu_s " << p.physical[1];
  }
  // Across the wall-friction range 0.1 -> 0.9 the base share drops by Janssen's
  // exp(-0.4 K) - exp(-3.6 K) = 0.59 at K = 0.35; require at least half of that drop.
  for (std::size_t s = 0; s < 3; ++s) EXPECT_LT(r.points[24 + s].mean[ratio], r.points[s].mean[ratio] - 0.3) << s;
}
