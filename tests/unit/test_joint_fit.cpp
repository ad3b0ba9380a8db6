// The cuboid chamber as a test of `calib fit` beside the oedometer (issue 18, part 1): the job
// file's per-test apparatus, the chamber run through the engine interface as an oedometer
// test's series (the lid as the piston), its force balance, and one fit whose evaluations run
// both apparatus (data/examples/joint_fit/job.toml).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/chamber.hpp"
#include "core/wall_pressure.hpp"
#include "evaluate/checks.hpp"
#include "io/config.hpp"
#include "native/chamber.hpp"
#include "native/engine.hpp"
#include "study/calibration.hpp"
#include "../common/expect_config_error.hpp"

using namespace graincal;
using graincal::test_support::expect_config_error;

namespace {

namespace fs = std::filesystem;
const fs::path kJob = fs::path(GRAINCAL_SOURCE_DIR) / "data" / "examples" / "joint_fit" / "job.toml";

TEST(JointFit, EachTestCarriesItsOwnApparatus) {
  const CalibrationJob job = load_job_file(kJob);
  ASSERT_EQ(job.tests.size(), 2u);
  const Oedometer& cylinder = job.tests[0].scenario.apparatus;
  const Oedometer& chamber = job.tests[1].scenario.apparatus;
  EXPECT_FALSE(cylinder.is_chamber());
  EXPECT_DOUBLE_EQ(cylinder.diameter_m, 0.05);
  ASSERT_TRUE(chamber.is_chamber());
  EXPECT_DOUBLE_EQ(cross_section_area_m2(chamber), 0.05 * 0.03);
  EXPECT_DOUBLE_EQ(chamber.fill_height_m, 0.04);
  // The chamber test as the chamber runs it: the lid to the target force over the box's face.
  const ChamberTest t = chamber_test_of(job.tests[1].scenario);
  EXPECT_DOUBLE_EQ(t.protocol.target_pressure_pa, 1000.0 / (0.05 * 0.03));
  EXPECT_DOUBLE_EQ(t.chamber.fill_height_m, 0.04);
  EXPECT_DOUBLE_EQ(t.numerics.lid_speedup, job.tests[1].scenario.numerics.piston_speedup);
}

fs::path job_variant(const std::string& name, const std::string& from, const std::string& to) {
  std::ifstream in(kJob);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  const fs::path file = kJob.parent_path() / fmt::format(".{}_{}.toml", name, ::getpid());  // beside its CSVs
  std::ofstream(file) << s;
  return file;
}

int line_of(const fs::path& file, const std::string& text) {
  std::ifstream in(file);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    if (line.find(text) != std::string::npos) return n;
  }
  return 0;
}

TEST(JointFit, ApparatusErrorsNameTheField) {
  const fs::path a = job_variant("a", "thickness_m = 0.03", "diameter_m = 0.03");
  expect_config_error([&] { load_job_file(a); },
                      fmt::format("{}:{}: field 'test[1].apparatus.diameter_m': a cuboid_chamber has width_m and thickness_m, not a "
                                  "diameter",
                                  a.string(), line_of(a, "diameter_m = 0.03")));
  const fs::path b = job_variant("b", "type = \"cuboid_chamber\"", "type = \"hopper\"");
  expect_config_error([&] { load_job_file(b); },
                      fmt::format("{}:{}: field 'test[1].apparatus.type': 'hopper' is not 'cylinder_oedometer' or 'cuboid_chamber'",
                                  b.string(), line_of(b, "hopper")));
  const fs::path c = job_variant("c", "thickness_m = 0.03", "thickness_m = 0.02");
  expect_config_error([&] { load_job_file(c); },
                      fmt::format("{}:{}: field 'test[1].particles': the largest grain is wider than a quarter of the chamber's "
                                  "thickness",
                                  c.string(), line_of(c, "name = \"chamber\"") - 1));  // the [[test]] line
  for (const fs::path& f : {a, b, c}) fs::remove(f);
}

// The native engine runs a chamber scenario as the chamber test (the same bits, the lid as the
// piston, the four walls' normal forces as the side wall's); the chamber's own force balance is
// tested in tests/unit/test_native_chamber.cpp.
TEST(JointFit, NativeEngineRunsTheChamberAsAnOedometerTest) {
  const CalibrationJob job = load_job_file(kJob);
  Scenario s = job.tests[1].scenario;
  s.packing_seed = 2;
  const fs::path dir = fs::temp_directory_path() / fmt::format("graincal_joint_{}", ::getpid());
  fs::remove_all(dir);
  native::NativeEngine engine;
  const auto r = engine.run(s, dir / "a", {});
  ASSERT_TRUE(r.has_value()) << r.error().message;
  const ChamberResult direct = native::run_chamber(chamber_test_of(s), {});
  ASSERT_EQ(r->series.size(), direct.series.size());
  for (std::size_t k = 0; k < direct.series.size(); ++k) {
    ASSERT_EQ(r->series.piston_force_n[k], direct.series.lid_force_n[k]) << k;
    ASSERT_EQ(r->series.piston_z_m[k], direct.series.lid_z_m[k]) << k;
    double walls = 0;
    for (const auto& w : direct.series.wall_normal_force_n) walls += w[k];
    ASSERT_EQ(r->series.wall_radial_force_n[k], walls) << k;
  }
  EXPECT_EQ(r->particle_count, direct.particle_count);
  const RunChecks checks = check_run(s, *r);
  EXPECT_NEAR(checks.fill_porosity, direct.fill_porosity, 1e-12);
  fs::remove_all(dir);
}

// Four evaluations of the joint fit: every one simulates both apparatus, and the result keeps
// the checks of both.
TEST(JointFit, EveryEvaluationSimulatesBothApparatus) {
  CalibrationJob job = load_job_file(kJob);
  job.run_dir = fs::temp_directory_path() / fmt::format("graincal_joint_fit_{}", ::getpid());
  fs::remove_all(job.run_dir);
  job.packing_seeds = {2};
  job.optimizer.max_evaluations = 4;
  native::NativeEngine engine;
  std::ostringstream sink;
  ProgressBoard board(sink, 1e9);
  Evaluator evaluator(engine, job.run_dir, 2, &board);
  const CalibrationResult r = calibrate(job, evaluator, board);
  ASSERT_FALSE(r.best.failed);
  ASSERT_EQ(r.best.replicates.size(), 2u);
  ASSERT_EQ(r.best.replicates[1].size(), 1u);
  // The chamber's series: the lid stops at the target force over the box's face.
  const TimeSeries& box = r.best.replicates[1][0].series;
  double peak = 0;
  for (double f : box.piston_force_n) peak = std::max(peak, f);
  EXPECT_GE(peak, 1000.0);
  EXPECT_LT(peak, 1200.0);
  EXPECT_EQ(r.checks.size(), 2u);
  // Each evaluation simulates two tests x one seed (the cache serves repeats).
  EXPECT_EQ(r.simulations_run + r.cache_hits, 2 * static_cast<int>(r.history.size()));
  EXPECT_TRUE(std::isfinite(r.best.nrmse));
  fs::remove_all(job.run_dir);
}

}  // namespace
