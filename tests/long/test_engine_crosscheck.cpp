// LIGGGHTS against the native kernel on the CI-scale oedometer (tests/data/ci_scale: 40 mm
// cylinder, about a hundred sunflower spheres). Minutes of LIGGGHTS: label `long`.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "io/config.hpp"
#include "verify/oedometer_crosscheck.hpp"

using namespace graincal;

namespace {

Scenario ci_scale() { return load_scenario_file(std::filesystem::path(GRAINCAL_TEST_DATA) / "ci_scale" / "scenario.toml"); }

liggghts::LiggghtsOptions options(const std::filesystem::path& dir) { return {"liggghts", 1, dir / "packings", {}, nullptr}; }

}  // namespace

TEST(EngineCrosscheck, SamePackingCurvesAgree) {
  const auto dir = std::filesystem::temp_directory_path() / "graincal_crosscheck_same";
  const auto cmp = verify::compare_same_packing(ci_scale(), options(dir), dir);
  ASSERT_TRUE(cmp) << cmp.error().message;
  std::printf("    same packing: %zu grains, NRMSE native vs liggghts %.4f (tol %.3f)\n", cmp->liggghts.particle_count,
              cmp->nrmse, verify::kSamePackingNrmse);
  EXPECT_EQ(cmp->liggghts.particle_count, cmp->native.particle_count);
  EXPECT_LE(cmp->nrmse, verify::kSamePackingNrmse);
}

TEST(EngineCrosscheck, IndependentFillsWithinSeedScatter) {
  const auto dir = std::filesystem::temp_directory_path() / "graincal_crosscheck_independent";
  const auto cmp = verify::compare_independent_fills(ci_scale(), options(dir), {1, 2, 3}, dir);
  ASSERT_TRUE(cmp) << cmp.error().message;
  std::printf("    independent fills: mean-curve NRMSE %.4f, scatter liggghts %.4f native %.4f, band %.4f\n",
              cmp->mean_difference_nrmse, cmp->liggghts_scatter_nrmse, cmp->native_scatter_nrmse, cmp->band_nrmse);
  EXPECT_TRUE(cmp->within_band());
}
