// Real LIGGGHTS at CI scale (a few seconds), and fake executables for failure classes.
#include <gtest/gtest.h>

#include <filesystem>

#include "evaluate/checks.hpp"
#include "fit/objective.hpp"
#include "io/config.hpp"
#include "liggghts/engine.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {
const std::string kData = GRAINCAL_TEST_DATA;

Scenario ci_scenario() { return load_scenario_file(kData + "/ci_scale/scenario.toml"); }

Expected<SimulationResult> run_with(const std::string& executable, const Scenario& s, const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  liggghts::LiggghtsEngine engine({executable, 1, dir / "packings"});
  return engine.run(s, dir / "run", {});
}
}  // namespace

TEST(LiggghtsOedometer, ReachesTargetAndClosesTheForceBalance) {
  const Scenario s = ci_scenario();
  const auto r = run_with("liggghts", s, fs::temp_directory_path() / "graincal-test-oedometer");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->particle_count, 60u);
  double peak = 0;
  for (double f : r->series.piston_force_n) peak = std::max(peak, f);
  EXPECT_GE(peak, s.protocol.target_force_n);
  EXPECT_LT(r->series.piston_force_n.back(), s.protocol.end_force_n + 1e-9);
  const RunChecks c = check_run(s, *r);
  // Static equilibrium of the bed: piston + weight = base + wall friction. Averaged over
  // 25-row windows (contact rattling is dynamics, not imbalance); 2 % is the bound.
  EXPECT_LT(c.max_force_balance_error, 0.02);
  EXPECT_GT(c.max_force_balance_error, 0.0);  // computed from real forces, not skipped
  EXPECT_NEAR(c.timestep_rayleigh_fraction, 0.25, 1e-12);
  EXPECT_GT(c.fill_porosity, 0.35);
  EXPECT_LT(c.fill_porosity, 0.6);
  EXPECT_LT(c.inertial_number, 1e-3);
  EXPECT_GT(r->max_overlap_ratio, r->mean_overlap_ratio);
  // The curve the objective sees starts at the preload stage and spans the protocol.
  const Branches b = split_branches(simulated_curve(*r), s.protocol.preload_force_n);
  EXPECT_GT(b.peak_displacement_m, 0.0);
  EXPECT_GT(b.loading.size(), 50u);
}

TEST(LiggghtsFailures, LostAtomsAreClassifiedFromTheLog) {
  const fs::path dir = fs::temp_directory_path() / "graincal-test-lost";
  const auto r = run_with(kData + "/fake_liggghts/lost_atoms.sh", ci_scenario(), dir);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Failure::Kind::lost_atoms);
  EXPECT_EQ(r.error().message.substr(0, 63), "ERROR: Lost atoms: original 98 current 97 (../thermo.cpp:398) (");
}

TEST(LiggghtsFailures, NaNIsClassified) {
  const auto r = run_with(kData + "/fake_liggghts/nan.sh", ci_scenario(), fs::temp_directory_path() / "graincal-test-nan");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Failure::Kind::nan);
}

TEST(LiggghtsFailures, AHungRunIsStoppedAtItsLimitAndReported) {
  Scenario s = ci_scenario();
  s.numerics.wall_time_limit_s = 1;
  const fs::path dir = fs::temp_directory_path() / "graincal-test-hang";
  const auto r = run_with(kData + "/fake_liggghts/hang.sh", s, dir);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Failure::Kind::timeout);
  EXPECT_EQ(r.error().message.substr(0, 34), "LIGGGHTS did not finish within 1 s");
}
