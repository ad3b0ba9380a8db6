// A short native oedometer run (tests/common/small_oedometer.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "native/oedometer.hpp"
#include "native/reference_materials.hpp"
#include "../common/small_oedometer.hpp"

using namespace graincal;
using graincal::test_scenarios::small_oedometer;

namespace {

const SimulationResult& run_once() {
  static const SimulationResult r = [] {
    const auto dir = std::filesystem::temp_directory_path() / "graincal_native_oedometer";
    std::filesystem::remove_all(dir);
    return native::run_oedometer(small_oedometer(), dir);
  }();
  return r;
}

}  // namespace

TEST(NativeOedometer, ReachesTargetAndUnloads) {
  const SimulationResult& r = run_once();
  const Scenario s = small_oedometer();
  ASSERT_GT(r.series.size(), 10u);
  double peak = 0;
  int last_stage = 0;
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    peak = std::max(peak, r.series.piston_force_n[k]);
    EXPECT_GE(r.series.stage[k], last_stage) << "stages run in order";
    last_stage = r.series.stage[k];
  }
  EXPECT_GE(peak, s.protocol.target_force_n);
  EXPECT_LT(peak, 1.2 * s.protocol.target_force_n) << "the switch to unloading is prompt";
  EXPECT_EQ(last_stage, static_cast<int>(Stage::unloading));
  EXPECT_LE(r.series.piston_force_n.back(), s.protocol.end_force_n + 1.0);
  EXPECT_GT(r.particle_count, 50u);
  // Random packings of spheres in a narrow cylinder: porosity 0.4-0.55 (bed top as height).
  EXPECT_GT(r.fill_porosity, 0.35);
  EXPECT_LT(r.fill_porosity, 0.6);
  EXPECT_DOUBLE_EQ(r.timestep_s, timestep_s(s));
  EXPECT_TRUE(std::filesystem::exists(std::filesystem::temp_directory_path() /
                                      "graincal_native_oedometer" / "vtk" / "particles.pvd"));
}

TEST(NativeOedometer, ForceBalanceAtQuasiStaticStates) {
  // The bed at rest: piston + weight (down) = base + side-wall friction (up). With ~100
  // grains single contacts ring: instantaneous rows scatter by about 5 % at 30 N. Averages
  // over 25 rows (5 ms, several ringing periods) are quasi-static, their momentum change
  // divided by the window is small, so they must balance within 2 %.
  const SimulationResult& r = run_once();
  const double weight = r.particle_mass_kg * 9.81;
  constexpr int window = 25;
  double down = 0, up = 0;
  int rows = 0, windows = 0;
  double worst = 0, wall_share = 0;
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    if (r.series.stage[k] != static_cast<int>(Stage::loading) || r.series.piston_force_n[k] < 30)
      continue;
    down += r.series.piston_force_n[k] + weight;
    up += r.series.base_force_n[k] + r.series.wall_vertical_force_n[k];
    if (++rows % window == 0) {
      EXPECT_NEAR(down / window, up / window, 0.02 * down / window) << "window ending at row " << k;
      worst = std::max(worst, std::fabs(down - up) / down);
      wall_share = std::max(wall_share, r.series.wall_vertical_force_n[k] / r.series.piston_force_n[k]);
      down = up = 0;
      ++windows;
    }
  }
  EXPECT_GE(windows, 3);
  std::printf("    %d windows, worst imbalance %.2e of piston + weight; side wall carries up to %.0f %%\n",
              windows, worst, 100 * wall_share);
}

TEST(NativeOedometer, CompressesAGivenPackingFromADump) {
  // Round trip through the LIGGGHTS dump format, then the same compression protocol.
  const Scenario s = small_oedometer();
  const auto packing = native::insert_random_packing(s);
  const auto file = std::filesystem::temp_directory_path() / "graincal_native_packing.dump";
  {
    std::FILE* f = std::fopen(file.string().c_str(), "w");
    std::fprintf(f, "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n%zu\nITEM: ATOMS id type x y z radius\n",
                 packing.size());
    for (std::size_t i = 0; i < packing.size(); ++i)
      std::fprintf(f, "%zu 1 %.17g %.17g %.17g %.17g\n", i + 1, packing[i].x_m, packing[i].y_m,
                   packing[i].z_m, packing[i].radius_m);
    std::fclose(f);
  }
  const auto read = native::read_liggghts_dump(file);
  ASSERT_EQ(read.size(), packing.size());
  const SimulationResult r = native::run_oedometer_from_packing(s, read, {});
  EXPECT_EQ(r.particle_count, packing.size());
  double peak = 0;
  for (double f : r.series.piston_force_n) peak = std::max(peak, f);
  EXPECT_GE(peak, s.protocol.target_force_n);
}

TEST(NativeOedometer, SettlesLikeTheLiggghtsDeckWhenAsked) {
  // PackingSettle::like_liggghts_deck: exactly kCompressionSettleTime_s with the material,
  // then the piston; the first approach row comes within one output interval after it.
  const Scenario s = small_oedometer();
  std::vector<native::Sphere> packing;
  for (const auto& p : native::insert_random_packing(s))
    if (p.z_m < 0.02) packing.push_back(p);
  const SimulationResult r =
      native::run_oedometer_from_packing(s, packing, {}, {}, native::PackingSettle::like_liggghts_deck);
  double first_approach = -1;
  for (std::size_t k = 0; k < r.series.size(); ++k)
    if (r.series.stage[k] >= static_cast<int>(Stage::approach)) {
      first_approach = r.series.time_s[k];
      break;
    }
  EXPECT_GE(first_approach, kCompressionSettleTime_s - 1e-12);
  EXPECT_LE(first_approach, kCompressionSettleTime_s + s.numerics.output_interval_s + 1e-12);
}
