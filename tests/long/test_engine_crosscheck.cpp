// LIGGGHTS against the native kernel on the CI-scale oedometer (tests/data/ci_scale: 40 mm
// cylinder, about a hundred sunflower spheres), elastic and with EEPA plasticity: the mean
// curves of three fills each within the seed band. Minutes of LIGGGHTS: label `long`. One
// packing compressed by both engines is no check at this size: the bed is chaotic, and on five
// packings the engines' curves differed by 0.01-0.13 NRMSE, as much as two packings differ
// (docs/results.md); tests/unit/test_engine_columns.cpp compares the contact laws on columns
// that cannot rearrange.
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

TEST(EngineCrosscheck, IndependentFillsPlasticWithinSeedScatter) {
  const auto dir = std::filesystem::temp_directory_path() / "graincal_crosscheck_independent_plastic";
  Scenario plastic = ci_scale();
  plastic.contact_plasticity_ratio = 0.35;
  const auto cmp = verify::compare_independent_fills(plastic, options(dir), {1, 2, 3}, dir);
  ASSERT_TRUE(cmp) << cmp.error().message;
  std::printf("    independent fills, lambda_p 0.35: mean-curve NRMSE %.4f, scatter liggghts %.4f native %.4f, band %.4f\n",
              cmp->mean_difference_nrmse, cmp->liggghts_scatter_nrmse, cmp->native_scatter_nrmse, cmp->band_nrmse);
  EXPECT_TRUE(cmp->within_band());
}

TEST(EngineCrosscheck, IndependentFillsWithinSeedScatter) {
  const auto dir = std::filesystem::temp_directory_path() / "graincal_crosscheck_independent";
  const auto cmp = verify::compare_independent_fills(ci_scale(), options(dir), {1, 2, 3}, dir);
  ASSERT_TRUE(cmp) << cmp.error().message;
  std::printf("    independent fills: mean-curve NRMSE %.4f, scatter liggghts %.4f native %.4f, band %.4f\n",
              cmp->mean_difference_nrmse, cmp->liggghts_scatter_nrmse, cmp->native_scatter_nrmse, cmp->band_nrmse);
  EXPECT_TRUE(cmp->within_band());
}
