// LIGGGHTS against the native kernel on the CI-scale oedometer (tests/data/ci_scale: 40 mm
// cylinder, about a hundred sunflower spheres), elastic, with EEPA plasticity and with grains
// as rigid 3-sphere clumps: the mean curves of three fills each within the seed band. Minutes of LIGGGHTS: label `long`. One
// packing compressed by both engines is no check at this size: the bed is chaotic, and on five
// packings the engines' curves differed by 0.01-0.13 NRMSE, as much as two packings differ
// (docs/results.md); tests/unit/test_engine_columns.cpp compares the contact laws on columns
// that cannot rearrange.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/config.hpp"
#include "verify/oedometer_crosscheck.hpp"

using namespace graincal;

namespace {

Scenario ci_scale() { return load_scenario_file(std::filesystem::path(GRAINCAL_TEST_DATA) / "ci_scale" / "scenario.toml"); }

liggghts::LiggghtsOptions options(const std::filesystem::path& dir) { return {"liggghts", 1, dir / "packings", {}, nullptr}; }

// Three fills per engine (seeds 1-3) in a folder of their own; prints the comparison.
verify::IndependentFillComparison independent_fills(const Scenario& s, const std::string& folder, const std::string& label) {
  const auto dir = std::filesystem::temp_directory_path() / folder;
  auto cmp = verify::compare_independent_fills(s, options(dir), {1, 2, 3}, dir);
  if (!cmp) throw std::runtime_error(cmp.error().message);
  std::printf("    independent fills%s: mean-curve NRMSE %.4f, scatter liggghts %.4f native %.4f, band %.4f\n", label.c_str(),
              cmp->mean_difference_nrmse, cmp->liggghts_scatter_nrmse, cmp->native_scatter_nrmse, cmp->band_nrmse);
  return std::move(*cmp);
}

}  // namespace

TEST(EngineCrosscheck, IndependentFillsPlasticWithinSeedScatter) {
  Scenario plastic = ci_scale();
  plastic.contact_plasticity_ratio = 0.35;
  EXPECT_TRUE(independent_fills(plastic, "graincal_crosscheck_independent_plastic", ", lambda_p 0.35").within_band());
}

TEST(EngineCrosscheck, IndependentFillsWithinSeedScatter) {
  EXPECT_TRUE(independent_fills(ci_scale(), "graincal_crosscheck_independent", "").within_band());
}

namespace {

// The CI-scale bed as clumps of aspect ratio 1.6 (the shape effect's example), poured by mass
// as clumps must be: 20 g, about the mass of the levelled 40 mm sphere bed at the clumps'
// looser packing.
Scenario ci_scale_clumps() {
  Scenario s = ci_scale();
  s.sizes.clump_aspect_ratio = 1.6;
  s.sample_mass_kg = 0.020;
  return s;
}

}  // namespace

TEST(EngineCrosscheck, IndependentFillsClumpsWithinSeedScatter) {
  const auto cmp = independent_fills(ci_scale_clumps(), "graincal_crosscheck_independent_clumps", ", clumps 1.6");
  for (std::size_t k = 0; k < cmp.seeds.size(); ++k)
    std::printf("    seed %u: mass %.5f / %.5f kg, grains %zu / %zu, porosity %.3f / %.3f (liggghts / native)\n",
                cmp.seeds[k], cmp.liggghts[k].particle_mass_kg, cmp.native[k].particle_mass_kg,
                cmp.liggghts[k].particle_count, cmp.native[k].particle_count, cmp.liggghts[k].fill_porosity,
                cmp.native[k].fill_porosity);
  EXPECT_TRUE(cmp.within_band());
}

TEST(EngineCrosscheck, SamePackingClumpsTheNativeKernelCompressesLiggghtsBodies) {
  // The clump deck's settled bodies (packing.dump with mol) compressed by both engines. One
  // chaotic packing is no check of the curves (the comment at the top); what is checked is
  // that the native kernel rebuilt LIGGGHTS' bodies: the same members, and the same mass
  // within 0.5 % (LIGGGHTS integrates a clump's mass by Monte Carlo with 100000 tries, the
  // native kernel exactly: three_sphere_row_properties).
  const auto dir = std::filesystem::temp_directory_path() / "graincal_crosscheck_same_clumps";
  const auto cmp = verify::compare_same_packing(ci_scale_clumps(), options(dir), dir);
  ASSERT_TRUE(cmp) << cmp.error().message;
  std::printf("    same packing, clumps 1.6: NRMSE %.4f; mass %.5f / %.5f kg, grains %zu / %zu (liggghts / native)\n",
              cmp->nrmse, cmp->liggghts.particle_mass_kg, cmp->native.particle_mass_kg, cmp->liggghts.particle_count,
              cmp->native.particle_count);
  EXPECT_EQ(cmp->native.particle_count, cmp->liggghts.particle_count);
  EXPECT_NEAR(cmp->native.particle_mass_kg, cmp->liggghts.particle_mass_kg, 0.005 * cmp->liggghts.particle_mass_kg);
}
