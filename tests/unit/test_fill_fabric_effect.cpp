// The fill-fabric effect: a pour from above the rim. Its decks release every grain falling at
// sqrt(2 g h); on the native kernel at CI scale (the 40 mm oedometer of tests/data/ci_scale,
// several packings each way) the drop densifies the bed and moves its signature's features.
#include <gtest/gtest.h>

#include <cmath>

#include "core/scenario_json.hpp"
#include "diagnosis/effects/registry.hpp"
#include "liggghts/deck_writer.hpp"
#include "support/effect_shift.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

CalibrationJob ci_job() { return test_support::ci_effect_job("fill_fabric", "native", {1, 2, 3, 4, 5, 6}); }

}  // namespace

TEST(FillFabricEffect, AddsToTheJobsPourAndReleasesTheGrainsFalling) {
  Scenario s = ci_job().tests.front().scenario;
  s.numerics.fill.pour_drop_height_m = 0.2;
  const Effect& fabric = find_effect("fill_fabric");
  EXPECT_TRUE(fabric.refills(s.numerics.fill));
  fabric.apply(s, {{fabric.parameters.front().name, 0.3}});
  EXPECT_DOUBLE_EQ(s.numerics.fill.pour_drop_height_m, 0.5);
  // Free fall from 0.5 m: v = sqrt(2 * 9.81 * 0.5) = 3.1321 m/s.
  EXPECT_NEAR(release_speed_m_s(s.numerics.fill), 3.13209, 1e-5);
  const std::string deck = liggghts::write_fill_deck(s).at(liggghts::kDeckName);
  EXPECT_NE(deck.find("vel constant 0.0 0.0 -3.1320919526731"), std::string::npos) << deck;
  // At rest the deck and the cache key are what they were before the field existed.
  Scenario at_rest = ci_job().tests.front().scenario;
  EXPECT_NE(liggghts::write_fill_deck(at_rest).at(liggghts::kDeckName).find("vel constant 0.0 0.0 0.0 "),
            std::string::npos);
  EXPECT_FALSE(to_json(at_rest)["numerics"]["fill"].contains("pour_drop_height_m"));
  EXPECT_DOUBLE_EQ(to_json(s)["numerics"]["fill"]["pour_drop_height_m"].get<double>(), 0.5);
}

TEST(FillFabricEffect, APourFromHigherMovesItsSignatureFeaturesOnTheNativeKernel) {
  const Effect& fabric = find_effect("fill_fabric");
  const auto pooled = test_support::planted_effect_shift(ci_job(), "fill_fabric", fabric.parameters.front().upper);
  // At this size (about 100 grains) only the fill's density rises clearly: a drop from the
  // bound, 1 m, raised it by 1.71 single-bed bands (six packings each way) while every curve
  // segment moved by under 0.2 bands. The threshold, one band, is 1.7 standard errors of the
  // difference of two six-packing means; the full-size shift is in
  // docs/decisions/0013-fill-fabric-and-weighed-beds.md.
  EXPECT_GT(test_support::feature_of(pooled, observable::bulk_density).z_mean, 1.0);
}
