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

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

CalibrationJob ci_job() {
  CalibrationJob job;
  job.name = "cohesion-ci";
  job.engine = "liggghts";
  job.parallel_runs = 2;
  job.packing_seeds = {1, 2, 3, 4};
  job.run_dir = std::filesystem::temp_directory_path() / "graincal_unit_cohesion";
  TestCase t;
  t.name = "d40";
  t.scenario = load_scenario_file(std::string(GRAINCAL_TEST_DATA) + "/ci_scale/scenario.toml");
  job.tests = {t};
  job.free = {{"shear_modulus_pa", {"particle.shear_modulus_pa"}, 2e6, 60e6, 11e6, Scale::log},
              {"static_friction", {"particle_particle.static_friction"}, 0.1, 1.0, 0.6, Scale::linear}};
  return job;
}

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
  const CalibrationJob job = ci_job();
  const auto engine = make_engine("liggghts", 1, job.run_dir);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs);
  const EngineDiagnosisModel model(job, evaluator);
  ASSERT_TRUE(model.implements("contact_cohesion"));
  const Effect& cohesion = find_effect("contact_cohesion");
  ParamValues values{{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}};
  const TestSet without = model.predict(values, {});
  values[cohesion.parameters.front().name] = cohesion.parameters.front().example;
  const TestSet with = model.predict(values, {"contact_cohesion"});
  ASSERT_EQ(model.failed_predictions(), 0);
  // Residuals with - without against the seed scatter of both (four packings each).
  const WhereAnalysis where = locate_gap(compute_residuals(with, without, SegmentSettings{}), SegmentSettings{});
  for (const auto& f : where.pooled)
    std::cout << fmt::format("[ measured ] {:<24} mean z {:+.2f}  rms z {:.2f}\n", f.feature, f.z_mean, f.z_rms);
  for (const auto& entry : cohesion.signature) {
    const auto it = std::find_if(where.pooled.begin(), where.pooled.end(),
                                 [&](const FeatureStats& f) { return f.feature == entry.feature; });
    ASSERT_NE(it, where.pooled.end()) << entry.feature;
    // Beyond the packing noise: the mean shift exceeds twice the band, the single-bed scatter
    // of the four packings (what one lab specimen would show), in the signature's direction.
    // Measured at the example value, 2e6 J/m3: base share -2.3, K -5.7, unloading tail +3.2,
    // residual strain +4.6, hysteresis +2.7 bands.
    const double expected_sign = entry.direction == Direction::raises ? 1.0 : -1.0;
    EXPECT_GT(expected_sign * it->z_mean, 2.0) << entry.feature << " z " << it->z_mean;
  }
}
