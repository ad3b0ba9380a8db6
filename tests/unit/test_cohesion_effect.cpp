// The cohesion effect on LIGGGHTS at CI scale: the 40 mm oedometer of tests/data/ci_scale,
// four packings, once without and once with cohesion at the effect's example value. Every
// feature its signature names must move in the signature's direction, beyond the packing
// noise; its decks carry SJKR cohesion on every pair.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "diagnosis/effects/registry.hpp"
#include "diagnosis/residuals.hpp"
#include "evaluate/engines.hpp"
#include "io/config.hpp"
#include "liggghts/deck_writer.hpp"
#include "study/engine_diagnosis_model.hpp"
#include "support/effect_shift.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

CalibrationJob ci_job() { return test_support::ci_effect_job("cohesion", "liggghts", {1, 2, 3, 4}); }

}  // namespace

TEST(CohesionEffect, DecksCarrySjkrCohesionOnEveryPair) {
  Scenario s = ci_job().tests.front().scenario;
  const Effect& cohesion = find_effect("contact_cohesion");
  cohesion.apply(s, {{cohesion.parameters.front().name, 4e5}});
  Packing packing;
  packing.spheres.push_back({0, 0, 0.004, 0.004, 759, 0});
  const std::string deck = liggghts::write_compression_deck(s, packing).at(liggghts::kDeckName);
  EXPECT_NE(deck.find("fix mcoh all property/global cohesionEnergyDensity peratomtypepair 2 400000 400000 400000 400000\n"),
            std::string::npos);
  // The grains, the base, the side wall and the piston: four contact laws with cohesion.
  std::size_t laws = 0;
  for (auto pos = deck.find("tangential history cohesion sjkr rolling_friction cdt"); pos != std::string::npos;
       pos = deck.find("tangential history cohesion sjkr rolling_friction cdt", pos + 1))
    ++laws;
  EXPECT_EQ(laws, 4u);
  // The fill stays cohesionless: with the reference fill it is the baseline's, packing for packing.
  EXPECT_EQ(liggghts::write_fill_deck(s).at(liggghts::kDeckName).find("cohesion"), std::string::npos);
}

TEST(CohesionEffect, PlantingItMovesItsSignatureFeatures) {
  const Effect& cohesion = find_effect("contact_cohesion");
  const auto pooled = test_support::planted_effect_shift(ci_job(), "contact_cohesion", cohesion.parameters.front().example);
  for (const auto& entry : cohesion.signature) {
    const FeatureStats& f = test_support::feature_of(pooled, entry.feature);
    // Beyond the packing noise: the mean shift exceeds twice the band, the single-bed scatter
    // of the four packings (what one lab specimen would show), in the signature's direction.
    // Measured at the example value, 2e6 J/m3: base share -2.3, K -5.7, unloading tail +3.2,
    // residual strain +4.6, hysteresis +2.7 bands.
    const double expected_sign = entry.direction == Direction::raises ? 1.0 : -1.0;
    EXPECT_GT(expected_sign * f.z_mean, 2.0) << entry.feature << " z " << f.z_mean;
  }
}
