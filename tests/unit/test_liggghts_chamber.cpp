// The cuboid chamber on LIGGGHTS (liggghts/chamber_deck.hpp) against the native kernel
// (native/chamber.hpp): the same tests, each engine filling its own packings, give porosity,
// effective modulus and pressure ratios that agree within the seed scatter; and the deck is
// built from numbers only.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <regex>

#include <fmt/format.h>

#include "io/config.hpp"
#include "liggghts/chamber_deck.hpp"
#include "numerics/statistics.hpp"
#include "study/rev_study.hpp"

using namespace graincal;

namespace {

namespace fs = std::filesystem;

// CI scale, as tests/unit/test_native_chamber.cpp: peas of 7.3 mm in a box 44 x 18 x 44 mm.
RevJob ci_job(const std::string& engine, const fs::path& dir) {
  RevJob job;
  job.name = "ci-" + engine;
  job.engine = engine;
  job.run_dir = dir / engine;
  job.base.material = load_material_file(fs::path(GRAINCAL_SOURCE_DIR) / "data" / "materials" / "pea.toml");
  job.base.sizes.radius_m = {3.65e-3};
  job.base.sizes.mass_fraction = {1};
  job.base.chamber.width_m = 0.044;
  job.base.chamber.height_m = 0.044;
  job.base.chamber.fill_height_m = 0.044;
  job.thicknesses_m = {0.018};
  job.packing_seeds = {1, 2, 3, 4, 5, 6};
  return job;
}

}  // namespace

TEST(LiggghtsChamber, IndependentFillsAgreeWithTheNativeKernelWithinSeedScatter) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("graincal_chamber_engines_{}", ::getpid());
  fs::remove_all(dir);
  const RevStudy liggghts = run_rev_study(ci_job("liggghts", dir), make_chamber_runner("liggghts"));
  const RevStudy native = run_rev_study(ci_job("native", dir), make_chamber_runner("native"));
  ASSERT_EQ(liggghts.failed, 0u);
  ASSERT_EQ(native.failed, 0u);
  for (std::size_t q = 0; q < native.decision.quantities.size(); ++q) {
    const std::vector<double>& a = liggghts.decision.quantities[q].values[0];
    const std::vector<double>& b = native.decision.quantities[q].values[0];
    const MeanAndDeviation ma = mean_and_deviation(a), mb = mean_and_deviation(b);
    const double se = std::sqrt(ma.standard_deviation * ma.standard_deviation / static_cast<double>(a.size()) +
                                mb.standard_deviation * mb.standard_deviation / static_cast<double>(b.size()));
    fmt::print("{}: LIGGGHTS {:.4g} +- {:.2g}, native {:.4g} +- {:.2g} (seed sd), {:.2f} standard errors apart\n",
               native.decision.quantities[q].key, ma.mean, ma.standard_deviation, mb.mean, mb.standard_deviation,
               std::fabs(ma.mean - mb.mean) / se);
    // Six packings per engine: the means' difference within 3 of its standard errors (a 1 %
    // two-sided level on each of four quantities). Native walls with friction 0.05 instead of
    // 0.29 move the porosity 3.8 and k_x 2.8 standard errors from LIGGGHTS' (measured; the
    // engines agree to 0.4-1.5).
    EXPECT_LT(std::fabs(ma.mean - mb.mean), 3 * se) << native.decision.quantities[q].key;
  }
  fs::remove_all(dir);
}

TEST(LiggghtsChamber, TheDeckHoldsNumbersAndLiggghtsWordsOnly) {
  ChamberTest t;
  t.material = load_material_file(fs::path(GRAINCAL_SOURCE_DIR) / "data" / "materials" / "pea.toml");
  t.sizes.radius_m = {3.65e-3};
  t.sizes.mass_fraction = {1};
  const liggghts::DeckFiles deck = liggghts::write_chamber_deck(t);
  const std::string& text = deck.at(liggghts::kDeckName);
  // Neither the material's names nor its source reach the deck (LIGGGHTS has a shell command).
  EXPECT_EQ(text.find("pea"), std::string::npos);
  EXPECT_EQ(text.find("steel"), std::string::npos);
  EXPECT_EQ(text.find("shell"), std::string::npos);
  // The four side walls and the floor are primitives at the box's faces, the lid a mesh.
  EXPECT_NE(text.find("primitive type 2 xplane -0.059999999999999998"), std::string::npos);
  EXPECT_NE(text.find("primitive type 2 yplane 0.021999999999999999"), std::string::npos);
  EXPECT_NE(text.find("fix mlid all mesh/surface/stress file lid.stl"), std::string::npos);
  // Loading stops at the target pressure over the box's cross-section: 100 kPa x 0.12 x 0.044 m.
  EXPECT_NE(text.find("${fl} >= 527.99999999999989"), std::string::npos);
}
