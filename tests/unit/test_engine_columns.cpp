// Both engines against each other and against the quasi-static analytic piston height, per
// contact law, on a packing that cannot rearrange: stacked columns of equal spheres
// (verify::column_packing). A random bed is chaotic at any size these tests afford (the
// engines' different summation orders grow into different contact networks: on the CI-scale
// bed one packing's curves differ by 0.01-0.13 NRMSE between the engines, as much as two
// packings differ), so a contact law is compared here, where only the law shapes the curve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "io/config.hpp"
#include "verify/oedometer_crosscheck.hpp"

using namespace graincal;

namespace {

constexpr int kColumns = 6, kLayers = 2;
constexpr double kRing_m = 0.010;

Scenario column_scenario(double plasticity_ratio, double cohesion_j_m3 = 0) {
  Scenario s = load_scenario_file(std::filesystem::path(GRAINCAL_TEST_DATA) / "ci_scale" / "scenario.toml");
  s.sizes = {{0.004}, {1.0}};
  s.contact_plasticity_ratio = plasticity_ratio;
  s.cohesion_energy_density_j_m3 = cohesion_j_m3;
  return s;
}

verify::ColumnComparison compare(const Scenario& s, const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("graincal_columns_" + name);
  std::filesystem::remove_all(dir);
  const auto cmp = verify::compare_on_columns(s, kColumns, kLayers, kRing_m, {"liggghts", 1, dir / "packings", {}, nullptr}, dir);
  if (!cmp) throw std::runtime_error(cmp.error().message);
  const double travel = 2 * 0.004 * kLayers - cmp->liggghts_heights.analytic_peak_z_m;
  std::printf("    %s: NRMSE native vs liggghts %.2e; piston height - analytic, over the travel %.3e m:\n", name.c_str(),
              cmp->nrmse, travel);
  for (const auto& [engine, h] : {std::pair{"liggghts", cmp->liggghts_heights}, std::pair{"native", cmp->native_heights}})
    std::printf("      %-8s peak %+.2e  end %+.2e (end - peak: %.4e m)\n", engine, (h.peak_z_m - h.analytic_peak_z_m) / travel,
                (h.end_z_m - h.analytic_end_z_m) / travel, h.end_z_m - h.peak_z_m);
  return *cmp;
}

}  // namespace

// 1 %: measured 1.3e-3 (Hertz) and 2.4e-3 (EEPA); a native law that unloaded elastically where
// LIGGGHTS unloads plastically would differ by about 0.4 of the travel on the unloading branch.
constexpr double kEnginesNrmse = 0.01;
// 0.5 % of the peak travel: the quasi-static heights leave out the damping at the piston's speed
// and the piston's stop within one force-check interval; measured at most 0.14 %. Hertz
// unloading on the EEPA columns would end 0.54 mm (44 % of the travel) too high.
constexpr double kAnalyticShare = 0.005;

void expect_agreement(const verify::ColumnComparison& c) {
  EXPECT_LE(c.nrmse, kEnginesNrmse);
  const double travel = 2 * 0.004 * kLayers - c.liggghts_heights.analytic_peak_z_m;
  for (const auto* h : {&c.liggghts_heights, &c.native_heights}) {
    EXPECT_NEAR(h->peak_z_m, h->analytic_peak_z_m, kAnalyticShare * travel);
    EXPECT_NEAR(h->end_z_m, h->analytic_end_z_m, kAnalyticShare * travel);
  }
}

TEST(EngineColumns, HertzColumnsFollowTheAnalyticHeightsOnBothEngines) { expect_agreement(compare(column_scenario(0), "hertz")); }

TEST(EngineColumns, EepaColumnsFollowTheAnalyticHeightsOnBothEngines) {
  const auto plastic = compare(column_scenario(0.35), "eepa");
  expect_agreement(plastic);
  // The plastic set is there to see: the EEPA columns end well below the Hertz ones.
  const double hertz_end = verify::column_piston_z_m(column_scenario(0), kColumns, kLayers, 2.0);
  EXPECT_LT(plastic.native_heights.end_z_m, hertz_end - 0.3 * (2 * 0.004 * kLayers - plastic.native_heights.peak_z_m));
}

TEST(EngineColumns, SjkrColumnsFollowTheAnalyticHeightsOnBothEngines) {
  // 2e6 J/m3: the middle of the cohesion effect's range (0 to 4e6).
  const auto cohesive = compare(column_scenario(0, 2e6), "sjkr");
  expect_agreement(cohesive);
  // The attraction is there to see: the cohesive columns end lower than the Hertz ones.
  const double hertz_end = verify::column_piston_z_m(column_scenario(0), kColumns, kLayers, 2.0);
  EXPECT_LT(cohesive.native_heights.end_z_m, hertz_end - 0.1 * (2 * 0.004 * kLayers - cohesive.native_heights.peak_z_m));
}
