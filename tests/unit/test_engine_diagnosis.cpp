// The engine-backed diagnosis model: effects map onto the right Scenario fields, the deck
// writer emits plasticity/polydispersity settings only when active (elastic decks and cache
// keys unchanged), and the EEPA damping matches Hertz's at the reference overlap.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <regex>

#include "study/engine_diagnosis.hpp"
#include "diagnosis/effects/registry.hpp"
#include "core/eepa.hpp"
#include "core/error.hpp"
#include "core/packing.hpp"
#include "core/scenario_json.hpp"
#include "evaluate/engines.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"
#include "liggghts/deck_writer.hpp"
#include "native/reference_materials.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

Scenario base_scenario() {
  Scenario s;
  s.material = native::sunflower_on_steel();
  s.material.particle_particle.static_friction = 0.6;
  s.material.particle_wall.static_friction = 0.3;
  s.fill_material = s.material;
  s.sizes = {{0.0035, 0.0040, 0.0045}, {0.3, 0.4, 0.3}};
  s.apparatus = {0.04, 0.08, 0.04};
  return s;
}

double relative_spread(const SizeDistribution& d) {
  const double mean = d.mean_radius_m();
  double var = 0;
  for (std::size_t i = 0; i < d.radius_m.size(); ++i) var += d.mass_fraction[i] * std::pow(d.radius_m[i] - mean, 2);
  return std::sqrt(var) / mean;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto pos = text.find(what); pos != std::string::npos; pos = text.find(what, pos + 1)) ++n;
  return n;
}

Packing one_layer() {
  Packing p;
  p.spheres.push_back({0.0, 0.0, 0.004, 0.004, 759});
  p.spheres.push_back({0.01, 0.0, 0.004, 0.004, 759});
  return p;
}

}  // namespace

TEST(EngineEffects, WallFrictionScalesTheBaselineWallFrictionOnly) {
  Scenario s = base_scenario();
  apply_effects(s, {{"wall_friction_ratio", 0.45}}, {"wall_friction"});
  EXPECT_DOUBLE_EQ(s.material.particle_wall.static_friction, 0.3 * 0.45);
  EXPECT_DOUBLE_EQ(s.material.particle_particle.static_friction, 0.6);
  // The fill is the reference material's (fill_with_reference_material defaults to true).
  EXPECT_DOUBLE_EQ(s.fill_material.particle_wall.static_friction, 0.3);
  Scenario candidate_fill = base_scenario();
  candidate_fill.numerics.fill.fill_with_reference_material = false;
  apply_effects(candidate_fill, {{"wall_friction_ratio", 2.0}}, {"wall_friction"});
  EXPECT_DOUBLE_EQ(candidate_fill.fill_material.particle_wall.static_friction, 0.6);
}

TEST(EngineEffects, AbsentValuesLeaveTheScenarioAsItWas) {
  Scenario s = base_scenario();
  const std::string before = to_json(s).dump();
  apply_effects(s,
                {{"wall_friction_ratio", 1.0}, {"size_spread", 0.0}, {"packing_fraction_shift", 0.0},
                 {"plasticity_ratio", 0.0}, {"compliance", 3e-7}},
                {"wall_friction", "polydispersity", "packing_density", "contact_plasticity", "machine_compliance"});
  // Compliance is exact and applied to the curves, never to the scenario (else it would count twice).
  EXPECT_EQ(to_json(s).dump(), before);
}

TEST(EngineEffects, PolydispersityAddsSpreadInQuadratureAboutTheMean) {
  Scenario s = base_scenario();
  const double s0 = relative_spread(s.sizes);
  const double mean = s.sizes.mean_radius_m();
  ASSERT_NEAR(s0, std::sqrt(0.6 * 0.25e-6) / 0.004, 1e-15);
  apply_effects(s, {{"size_spread", 0.25}}, {"polydispersity"});
  // Rounding only (a few ulp of the radii): 1e-12 relative.
  EXPECT_NEAR(relative_spread(s.sizes), std::sqrt(s0 * s0 + 0.25 * 0.25), 1e-12);
  EXPECT_NEAR(s.sizes.mean_radius_m(), mean, 1e-15);
  EXPECT_EQ(s.sizes.mass_fraction, (std::vector<double>{0.3, 0.4, 0.3}));
  Scenario mono = base_scenario();
  mono.sizes = {{0.004}, {1.0}};
  EXPECT_THROW(apply_effects(mono, {{"size_spread", 0.1}}, {"polydispersity"}), ConfigError);
  Scenario wide = base_scenario();
  EXPECT_THROW(apply_effects(wide, {{"size_spread", 2.0}}, {"polydispersity"}), ConfigError);  // negative radii
}

TEST(EngineEffects, PackingDensityScalesTheFillFrictionOnly) {
  Scenario s = base_scenario();
  apply_effects(s, {{"packing_fraction_shift", -0.03}}, {"packing_density"});
  EXPECT_DOUBLE_EQ(s.fill_material.particle_particle.static_friction, 0.6 * 1.5);
  EXPECT_DOUBLE_EQ(s.fill_material.particle_wall.static_friction, 0.3 * 1.5);
  EXPECT_DOUBLE_EQ(s.material.particle_particle.static_friction, 0.6);
  Scenario dense = base_scenario();
  apply_effects(dense, {{"packing_fraction_shift", 0.06}}, {"packing_density"});
  EXPECT_DOUBLE_EQ(dense.fill_material.particle_particle.static_friction, 0.0);
}

TEST(EngineEffects, PlasticityAndUnknownEffects) {
  Scenario s = base_scenario();
  apply_effects(s, {{"plasticity_ratio", 0.35}}, {"contact_plasticity"});
  EXPECT_DOUBLE_EQ(s.contact_plasticity_ratio, 0.35);
  // Clumps fill by mass: a levelled scenario is refused with the reason.
  try {
    apply_effects(s, {{"aspect_ratio", 1.6}}, {"particle_shape"});
    ADD_FAILURE() << "no error for clumps without a fill mass";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "particle_shape: clumps need the fill mass of every test (sample_mass_kg)");
  }
  Scenario massed = base_scenario();
  massed.sample_mass_kg = 0.02;
  apply_effects(massed, {{"aspect_ratio", 1.6}}, {"particle_shape"});
  EXPECT_DOUBLE_EQ(massed.sizes.clump_aspect_ratio, 1.6);
  EXPECT_THROW(apply_effects(s, {}, {"no_such_effect"}), ConfigError);
}

TEST(EngineDeck, ElasticDecksAndCacheKeysDoNotMentionPlasticity) {
  const Scenario s = base_scenario();
  const auto deck = liggghts::write_compression_deck(s, one_layer()).at(liggghts::kDeckName);
  EXPECT_EQ(count(deck, "edinburgh"), 0u);
  EXPECT_EQ(count(deck, "UnloadingStiffness"), 0u);
  EXPECT_EQ(count(deck, "model hertz tangential history rolling_friction cdt"), 4u);  // pair, base, side, piston
  EXPECT_FALSE(to_json(s).contains("contact_plasticity_ratio"));
}

TEST(EngineDeck, PlasticityWritesEdinburghEverywhereInTheCompressionOnly) {
  Scenario plastic = base_scenario();
  plastic.contact_plasticity_ratio = 0.35;
  const auto deck = liggghts::write_compression_deck(plastic, one_layer()).at(liggghts::kDeckName);
  EXPECT_EQ(count(deck, "model edinburgh tangential history rolling_friction cdt"), 4u);
  EXPECT_EQ(count(deck, "hertz"), 0u);
  const std::string k = liggghts::number(1 / (1 - 0.35), "k");
  EXPECT_NE(deck.find("UnloadingStiffness peratomtypepair 2 " + k + " " + k + " " + k + " " + k), std::string::npos);
  EXPECT_NE(deck.find("overlapExponent scalar 1.5"), std::string::npos);
  // The fill (and so the cached packing) is the elastic one either way.
  EXPECT_EQ(liggghts::write_fill_deck(plastic).at(liggghts::kDeckName),
            liggghts::write_fill_deck(base_scenario()).at(liggghts::kDeckName));
  EXPECT_DOUBLE_EQ(to_json(plastic).at("contact_plasticity_ratio").get<double>(), 0.35);
  plastic.contact_plasticity_ratio = 1.0;
  EXPECT_THROW(liggghts::write_compression_deck(plastic, one_layer()), ConfigError);
}

TEST(EngineDeck, PolydispersityChangesOnlyTheRadiusTemplates) {
  Scenario wide = base_scenario();
  apply_effects(wide, {{"size_spread", 0.2}}, {"polydispersity"});
  const auto fill = liggghts::write_fill_deck(wide).at(liggghts::kDeckName);
  for (double r : wide.sizes.radius_m)
    EXPECT_NE(fill.find("radius constant " + liggghts::number(r, "r") + "\n"), std::string::npos);
  EXPECT_EQ(fill.find("radius constant " + liggghts::number(0.0035, "r") + "\n"), std::string::npos);
}

TEST(EngineDeck, EdinburghRestitutionGivesHertzDampingAtTheReferenceOverlap) {
  // LIGGGHTS hertz: gamma = 2 sqrt(5/6) |beta| sqrt(m Sn), Sn = 2 Y sqrt(R d);
  // edinburgh: gamma = sqrt(4 m kn / (1 + (pi / ln e)^2)), kn = 4/3 Y sqrt(R). Any Y, R, m.
  const double y = 1.5e7, r = 0.002, m = 2e-4, d = 8e-6, e = 0.5;
  const double pi = std::numbers::pi;
  const double beta = std::log(e) / std::sqrt(std::log(e) * std::log(e) + pi * pi);
  const double hertz = 2 * std::sqrt(5.0 / 6.0) * std::abs(beta) * std::sqrt(m * 2 * y * std::sqrt(r * d));
  const double e2 = edinburgh_restitution(e, d);
  const double eepa = std::sqrt(4 * m * (4.0 / 3.0) * y * std::sqrt(r) / (1 + std::pow(pi / std::log(e2), 2)));
  EXPECT_NEAR(eepa / hertz, 1.0, 1e-12);  // an identity up to rounding
  EXPECT_NEAR(e2, 0.96055, 5e-5);          // by hand: beta' = 0.012811
  EXPECT_DOUBLE_EQ(edinburgh_restitution(1.0, d), 1.0);
}

TEST(EngineDiagnosisModel, ImplementsWhatTheEngineCanDo) {
  CalibrationJob job;
  job.name = "t";
  job.free = {{"shear_modulus_pa", {"particle.shear_modulus_pa"}, 2e6, 60e6, 11e6, Scale::log},
              {"static_friction", {"particle_particle.static_friction"}, 0.1, 1.0, 0.6, Scale::linear}};
  job.packing_seeds = {1, 2};
  TestCase test;
  test.name = "d40";
  test.scenario = base_scenario();
  job.tests = {test};
  // An engine with the base model only and one with every capability (the real native kernel
  // has them all: NativeEepa.TheNativeEngineRunsPlasticAndCohesiveContactsAndClumps).
  struct Fake final : Engine {
    std::string engine_name;
    bool full_model = false;
    std::string name() const override { return engine_name; }
    bool supports(EngineCapability) const override { return full_model; }
    std::string version() const override { return "0"; }
    std::string fingerprint(const Scenario& s) const override { return to_json(s).dump(); }
    Expected<SimulationResult> run(const Scenario&, const std::filesystem::path&, const ProgressFn&) const override {
      return tl::unexpected(Failure{Failure::Kind::engine_error, "not run"});
    }
  };
  Fake native_engine, liggghts_engine;
  native_engine.engine_name = "native";
  liggghts_engine.engine_name = "liggghts";
  liggghts_engine.full_model = true;
  Evaluator en(native_engine, std::filesystem::temp_directory_path() / "graincal_edm_n", 1);
  Evaluator el(liggghts_engine, std::filesystem::temp_directory_path() / "graincal_edm_l", 1);
  const EngineDiagnosisModel mn(job, en), ml(job, el);
  EXPECT_FALSE(mn.implements("contact_plasticity"));
  EXPECT_TRUE(ml.implements("contact_plasticity"));
  EXPECT_FALSE(mn.implements("particle_shape"));  // an engine with spheres only
  EXPECT_TRUE(ml.implements("particle_shape"));
  for (const auto* m : {&mn, &ml}) {
    EXPECT_TRUE(m->implements("wall_friction"));
    EXPECT_TRUE(m->implements("polydispersity"));
    EXPECT_TRUE(m->implements("packing_density"));
  }
  const auto params = ml.baseline_parameters();
  ASSERT_EQ(params.size(), 2u);
  EXPECT_EQ(params[0].unit, "Pa");
  EXPECT_TRUE(params[0].log_scale);
  EXPECT_EQ(params[1].unit, "1");
  // Parameters and effects reach every replicate scenario; seeds come from the job.
  const auto sc = ml.scenarios({{"shear_modulus_pa", 20e6}, {"static_friction", 0.4}, {"plasticity_ratio", 0.2},
                                {"wall_friction_ratio", 2.0}},
                               {"contact_plasticity", "wall_friction"});
  ASSERT_EQ(sc.size(), 1u);
  ASSERT_EQ(sc[0].size(), 2u);
  EXPECT_EQ(sc[0][0].packing_seed, 1u);
  EXPECT_EQ(sc[0][1].packing_seed, 2u);
  EXPECT_DOUBLE_EQ(sc[0][1].material.particle.shear_modulus_pa, 20e6);
  EXPECT_DOUBLE_EQ(sc[0][1].material.particle_particle.static_friction, 0.4);
  EXPECT_DOUBLE_EQ(sc[0][1].material.particle_wall.static_friction, 0.6);
  EXPECT_DOUBLE_EQ(sc[0][1].contact_plasticity_ratio, 0.2);
  // A prediction whose replicates all fail is a strain-1 bed, never a silent empty curve.
  const TestSet p = mn.predict(mn.nominal(), {});
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(mn.failed_predictions(), 1);
  EXPECT_DOUBLE_EQ(p[0].loading.displacement_m.front(), 0.04);
}


namespace {

// A job of one 40 mm test (preload 10 N, 200 N, unload to 5 N; two perturbed replicates) on
// packing seed 2, G and mu_s free, in a fresh temporary run folder named after it.
CalibrationJob spring_job(const std::string& name) {
  CalibrationJob job;
  job.name = name;
  job.parallel_runs = 1;
  job.packing_seeds = {2};
  job.run_dir = std::filesystem::temp_directory_path() / ("graincal_unit_" + name);
  std::filesystem::remove_all(job.run_dir);
  TestCase t;
  t.name = "d40";
  t.scenario = base_scenario();
  t.scenario.protocol.preload_force_n = 10;
  t.scenario.protocol.target_force_n = 200;
  t.scenario.protocol.end_force_n = 5;
  t.scenario.numerics.perturbation_replicates = 2;
  job.tests = {t};
  job.free = {{"shear_modulus_pa", {"particle.shear_modulus_pa"}, 2e6, 60e6, 11e6, Scale::log},
              {"static_friction", {"particle_particle.static_friction"}, 0.1, 1.0, 0.6, Scale::linear}};
  return job;
}

// A cheap self-check of the compliance case (and of the null case when asked): three
// predictions per fit and a noise probe of three replicates.
EngineSelfCheckSettings compliance_self_check(bool include_null) {
  EngineSelfCheckSettings s;
  s.diagnosis = dem_diagnosis_profile(3);
  s.effects = {"machine_compliance"};
  s.include_null = include_null;
  s.noise_probe_replicates = 3;
  return s;
}

}  // namespace

// A stand-in engine whose every (packing seed, perturbation) run is a different bed: a
// power-law loading d = d_peak (F / F_max)^(2/3) and a linear unloading to 40 % of the peak,
// with d_peak scaled by 1 + 0.02 e, e a fixed pseudo-random number of (seed, perturbation),
// and 1 / G^(1/3) as the parameter response. Fast and exact where the native kernel ignores
// the perturbation (its runs are bitwise equal).
struct ChaoticSpringEngine final : Engine {
  std::string name() const override { return "chaotic-spring"; }
  std::string version() const override { return "1"; }
  std::string fingerprint(const Scenario& s) const override { return to_json(s).dump(); }
  Expected<SimulationResult> run(const Scenario& s, const std::filesystem::path&, const ProgressFn&) const override {
    const double e = std::sin(12.9898 * s.packing_seed + 78.233 * s.perturbation + 1.0);
    const double peak = 2e-3 * (1 + 0.02 * e) * std::cbrt(11e6 / s.material.particle.shear_modulus_pa);
    const double h0 = s.apparatus.fill_height_m, f_max = s.protocol.target_force_n;
    SimulationResult r;
    r.engine = name();
    r.particle_count = 100;
    r.particle_mass_kg = 0.02;
    r.bed_height_after_fill_m = h0;
    auto row = [&](Stage stage, double f, double d) {
      r.series.time_s.push_back(static_cast<double>(r.series.size()) * 1e-3);
      r.series.stage.push_back(static_cast<int>(stage));
      r.series.piston_z_m.push_back(h0 - d);
      r.series.piston_force_n.push_back(f);
      r.series.base_force_n.push_back(0.8 * f);
      r.series.wall_vertical_force_n.push_back(0.2 * f);
      r.series.wall_radial_force_n.push_back(0.5 * f);
      r.series.kinetic_energy_j.push_back(0);
      r.series.bed_height_m.push_back(h0 - d);
    };
    for (int k = 0; k <= 400; ++k) {
      const double f = f_max * k / 400.0;
      row(f < s.protocol.preload_force_n ? Stage::preload : Stage::loading, f, peak * std::pow(f / f_max, 2.0 / 3.0));
    }
    for (int k = 1; k <= 400; ++k) {
      const double f = f_max * (1 - k / 400.0);
      row(Stage::unloading, f, peak * (0.4 + 0.6 * f / f_max));
    }
    return r;
  }
};

// The noise probe: once measured, every prediction's band is the probe's relative scatter
// (the same fraction at another parameter point, replicates - 1 degrees of freedom), where
// without it a prediction's band is its own two replicates'. An engine whose replicates are
// bitwise equal (the native kernel) gives no probe.
TEST(EngineDiagnosisModel, TheNoiseProbeGivesEveryPredictionItsMeasuredBand) {
  CalibrationJob job = spring_job("noise-probe");
  ChaoticSpringEngine engine;
  Evaluator evaluator(engine, job.run_dir, job.parallel_runs);
  EngineDiagnosisModel model(job, evaluator);
  const ParamValues at = {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}};
  const ParamValues other = {{"shear_modulus_pa", 14e6}, {"static_friction", 0.5}};
  const auto fraction = [](const TestCurves& c, const char* obs) {
    return c.observable_scatter.at(obs) / std::abs(c.observables.at(obs));
  };
  const TestSet own = model.predict(other, {});
  ASSERT_EQ(own.size(), 1u);
  EXPECT_EQ(own[0].scatter_dof, 0.0);

  EXPECT_THROW(
      {
        try {
          model.measure_noise(at, 2, EngineDiagnosisModel::NoiseSource::perturbations);
        } catch (const ConfigError& e) {
          EXPECT_STREQ(e.what(), "noise probe: 2 replicates give no usable scatter; use 3 or more");
          throw;
        }
      },
      ConfigError);
  model.measure_noise(at, 6, EngineDiagnosisModel::NoiseSource::perturbations);
  EXPECT_EQ(model.noise_dof(0), 5.0);
  const TestSet p_at = model.predict(at, {});
  const TestSet p_other = model.predict(other, {});
  EXPECT_EQ(p_at[0].scatter_dof, 5.0);
  EXPECT_EQ(p_other[0].scatter_dof, 5.0);
  // The peak strain scales with d_peak, so its relative scatter is that of 1 + 0.02 e over
  // the six replicates, computed here by hand.
  double mean = 0, ss = 0;
  std::vector<double> peaks;
  for (std::uint32_t k = 0; k < 6; ++k) peaks.push_back(1 + 0.02 * std::sin(12.9898 * 2 + 78.233 * k + 1.0));
  for (double v : peaks) mean += v / 6;
  for (double v : peaks) ss += (v - mean) * (v - mean);
  const double expected = std::sqrt(ss / 5) / mean;
  // 1e-6: the peak strain is read off the force grid by interpolation of the sampled curve.
  EXPECT_NEAR(fraction(p_at[0], observable::peak_strain), expected, 1e-6);
  for (const char* obs : {observable::peak_strain, observable::unloading_modulus, observable::residual_strain})
    // The same relative band at both points (measured once; 1e-12: rounding only).
    EXPECT_NEAR(fraction(p_at[0], obs), fraction(p_other[0], obs), 1e-12) << obs;
  // ... and no longer the scatter of the other point's own two replicates.
  EXPECT_GT(std::abs(fraction(own[0], observable::peak_strain) - expected), 0.1 * expected);
  // Curve bands: the probe's fraction of the peak, times this prediction's peak.
  const double peak_at = std::abs(p_at[0].loading.displacement_m.back());
  const double peak_other = std::abs(p_other[0].loading.displacement_m.back());
  const std::size_t last = p_at[0].loading.size() - 1;
  EXPECT_NEAR(p_other[0].loading.scatter_m[last] / peak_other, p_at[0].loading.scatter_m[last] / peak_at, 1e-12);
  EXPECT_NEAR(p_at[0].loading.scatter_m[last] / peak_at, expected, 1e-6);
  // The packing lottery: the six beds, each the probe's own run with the measured band (its
  // peak strain that bed's, 1 + 0.02 e_k times the mean).
  EXPECT_TRUE(EngineDiagnosisModel(job, evaluator).packing_lottery(at).empty());  // no probe, no lottery
  const std::vector<TestSet> lottery = model.packing_lottery(at);
  ASSERT_EQ(lottery.size(), 6u);
  for (std::size_t k = 0; k < lottery.size(); ++k) {
    ASSERT_EQ(lottery[k].size(), 1u);
    EXPECT_EQ(lottery[k][0].scatter_dof, 5.0);
    EXPECT_NEAR(lottery[k][0].observables.at(observable::peak_strain) / lottery[0][0].observables.at(observable::peak_strain),
                peaks[k] / peaks[0], 1e-6) << k;
    const double peak_k = std::abs(lottery[k][0].loading.displacement_m.back());
    EXPECT_NEAR(lottery[k][0].loading.scatter_m[last] / peak_k, expected, 1e-6) << k;
  }
  // At other values: the same six beds run there (the spring's stiffness follows G).
  const std::vector<TestSet> lottery_other = model.packing_lottery(other);
  ASSERT_EQ(lottery_other.size(), 6u);
  EXPECT_NEAR(lottery_other[0][0].loading.displacement_m.back(), model.predict(other, {})[0].loading.displacement_m.back(),
              0.1 * std::abs(lottery_other[0][0].loading.displacement_m.back()));
  EXPECT_GT(std::abs(lottery_other[0][0].loading.displacement_m.back() - lottery[0][0].loading.displacement_m.back()),
            0.05 * std::abs(lottery[0][0].loading.displacement_m.back()));

  // Bitwise-equal replicates (two seeds, perturbations ignored): two distinct beds, not 12.
  struct Deterministic final : Engine {
    ChaoticSpringEngine inner;
    std::string name() const override { return "deterministic-spring"; }
    std::string version() const override { return "1"; }
    std::string fingerprint(const Scenario& s) const override { return to_json(s).dump(); }
    Expected<SimulationResult> run(const Scenario& s, const std::filesystem::path& d, const ProgressFn& p) const override {
      Scenario unperturbed = s;
      unperturbed.perturbation = 0;
      return inner.run(unperturbed, d, p);
    }
  } deterministic;
  job.packing_seeds = {2, 3};
  Evaluator evaluator2(deterministic, job.run_dir / "deterministic", 1);
  EngineDiagnosisModel model2(job, evaluator2);
  model2.measure_noise(at, 6, EngineDiagnosisModel::NoiseSource::perturbations);
  EXPECT_EQ(model2.noise_dof(0), 0.0);  // not adopted: each prediction keeps its own band
  EXPECT_TRUE(model2.packing_lottery(at).empty());
  // New packings instead: seeds 2 and 3 (the job's) and 4..7, six distinct beds.
  model2.measure_noise(at, 6, EngineDiagnosisModel::NoiseSource::packings);
  EXPECT_EQ(model2.noise_dof(0), 5.0);
  EXPECT_EQ(model2.packing_lottery(at).size(), 6u);
}

// The decisive-test stage's variants: the other of the 100/200 mm cylinders (here twice the
// 40 mm one) at the same bed height and stresses, and half the bed; the spring engine's travel
// does not depend on the force, so the peak strain stays at 2x and doubles on half the bed.
TEST(EngineDiagnosisModel, VariantTestsScaleTheCylinderTheForcesAndTheBed) {
  CalibrationJob job = spring_job("variants");
  ChaoticSpringEngine engine;
  Evaluator evaluator(engine, job.run_dir, job.parallel_runs);
  EngineDiagnosisModel model(job, evaluator);
  const auto variants = model.test_variants();
  ASSERT_EQ(variants.size(), 2u);
  EXPECT_EQ(variants[0].name, "second diameter (80 mm cylinder, the same bed height and stresses)");
  EXPECT_EQ(variants[0].diameter_factor, 2.0);
  EXPECT_EQ(variants[1].name, "second bed height (20 mm bed in the same cylinder)");
  EXPECT_EQ(variants[1].bed_height_factor, 0.5);

  const ParamValues at = {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}};
  const TestSet own = model.predict(at, {});
  const int runs_before = evaluator.simulations_run();
  const TestSet wide = model.predict_variant(variants[0], at, {});
  EXPECT_EQ(evaluator.simulations_run() - runs_before, 2);  // one seed x two perturbations, new runs
  ASSERT_EQ(wide.size(), 1u);
  EXPECT_EQ(wide[0].loading.force_n.back(), 4 * own[0].loading.force_n.back());  // 800 N: the same stress
  EXPECT_EQ(wide[0].zero_force_n, 4 * own[0].zero_force_n);
  EXPECT_NEAR(wide[0].piston_area_m2, 4 * own[0].piston_area_m2, 1e-15);
  EXPECT_EQ(wide[0].bed_height_m, own[0].bed_height_m);
  // 1e-6: the peak strain is read off the force grid by interpolation of the sampled curve.
  EXPECT_NEAR(wide[0].observables.at(observable::peak_strain), own[0].observables.at(observable::peak_strain), 1e-6);
  const TestSet shallow = model.predict_variant(variants[1], at, {});
  EXPECT_EQ(shallow[0].bed_height_m, 0.5 * own[0].bed_height_m);
  EXPECT_NEAR(shallow[0].observables.at(observable::peak_strain), 2 * own[0].observables.at(observable::peak_strain),
              1e-6);
  // Once the noise is measured, no variant's band is below the job's test's relative band.
  model.measure_noise(at, 6, EngineDiagnosisModel::NoiseSource::perturbations);
  const TestSet measured_band = model.predict(at, {});
  const TestSet wide_banded = model.predict_variant(variants[0], at, {});
  const auto fraction = [](const TestCurves& c, const char* obs) {
    return c.observable_scatter.at(obs) / std::abs(c.observables.at(obs));
  };
  EXPECT_GE(fraction(wide_banded[0], observable::peak_strain), fraction(measured_band[0], observable::peak_strain) - 1e-12);
  EXPECT_GE(wide_banded[0].loading.scatter_m.back() / std::abs(wide_banded[0].loading.displacement_m.back()),
            measured_band[0].loading.scatter_m.back() / std::abs(measured_band[0].loading.displacement_m.back()) - 1e-12);
}

// A self-check whose lab shares the model's only packing seed draws every test's lab bed from
// that seed (the second test of a two-height job was seeded + 1, a bed the model never
// filled, and its gap was packing noise, not chaos); another lab seed is offset per test.
TEST(EngineSelfCheck, ALabSharingTheModelsSeedFillsEveryTestFromIt) {
  CalibrationJob job = spring_job("selfcheck-two-heights");
  job.tests.front().name = "thick";
  TestCase thin = job.tests.front();
  thin.name = "thin";
  thin.scenario.apparatus.fill_height_m = 0.02;
  job.tests.push_back(thin);
  ChaoticSpringEngine engine;
  Evaluator evaluator(engine, job.run_dir, job.parallel_runs);
  const auto packing_seed_of = [](const std::filesystem::path& csv) {
    for (const auto& [key, value] : read_instron_csv(csv).header)
      if (key == "Packing seed") return value;
    return std::string("absent");
  };
  for (const std::uint32_t lab_seed : {2u, 9u}) {
    EngineSelfCheckSettings s = compliance_self_check(false);
    s.synthetic_seed = lab_seed;
    const std::filesystem::path out = job.run_dir / ("lab" + std::to_string(lab_seed));
    const auto r = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s, out);
    ASSERT_EQ(r.cases.size(), 1u);
    const auto dir = out / "machine_compliance";
    EXPECT_EQ(packing_seed_of(dir / "thick.csv"), std::to_string(lab_seed));
    EXPECT_EQ(packing_seed_of(dir / "thin.csv"), std::to_string(lab_seed == 2 ? 2 : lab_seed + 1));
  }
}

// The honest protocol: a case's diagnosis starts from a fit of its own synthetic lab (as a
// user's starts from `calib fit`), not from the truth; the fit gets the lab's measurements
// and a run folder of the case's own, and the report says where each case started.
TEST(EngineSelfCheck, ACaseStartsFromAFitOfItsOwnLab) {
  CalibrationJob job = spring_job("selfcheck-from-fit");
  ChaoticSpringEngine engine;
  Evaluator evaluator(engine, job.run_dir, job.parallel_runs);
  EngineSelfCheckSettings s = compliance_self_check(true);
  std::vector<std::filesystem::path> fit_folders;
  s.fit_lab = [&](const CalibrationJob& lab) {
    fit_folders.push_back(lab.run_dir);
    EXPECT_GT(lab.tests.front().measured.size(), 10u);
    EXPECT_TRUE(lab.tests.front().measured_is_synthetic);
    return ParamValues{{"shear_modulus_pa", 12.5e6}, {"static_friction", 0.55}};
  };
  const std::filesystem::path out = job.run_dir / "from_fit";
  const auto r = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s, out);
  ASSERT_EQ(r.cases.size(), 2u);
  EXPECT_EQ(fit_folders, (std::vector<std::filesystem::path>{out / "none" / "fit", out / "machine_compliance" / "fit"}));
  for (const auto& c : r.cases)
    EXPECT_EQ(c.started_from, "the lab's fit: shear_modulus_pa=1.25e+07, static_friction=0.55") << c.planted;
  EXPECT_NE(r.summary_table().find("| the lab's fit: shear_modulus_pa=1.25e+07, static_friction=0.55 |"), std::string::npos);
  // Without a fit the case says it started from the truth.
  s.fit_lab = nullptr;
  const auto from_truth = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s,
                                                job.run_dir / "from_truth");
  EXPECT_NE(from_truth.summary_table().find("| the truth |"), std::string::npos);
}

// Compliance the way labs handle it: with `blank_test`, the compliance case's lab records a
// blank run of its frame, which is fitted and subtracted from its tests; compliance is then no
// candidate and the case is correct when nothing is flagged. Without it the same frame leaves
// a gap (the control: the blank test is what takes it out).
TEST(EngineSelfCheck, ALabsBlankTestTakesItsFrameOutOfTheCase) {
  CalibrationJob job = spring_job("selfcheck-blank");
  ChaoticSpringEngine engine;
  Evaluator evaluator(engine, job.run_dir, job.parallel_runs);
  EngineSelfCheckSettings s = compliance_self_check(false);
  s.planted_values = {{"compliance", 1e-6}};  // 0.2 mm at 200 N, a tenth of the 2 mm peak
  s.diagnosis.candidates.fit_without_gap = true;  // so that the candidates' list says why compliance is none
  std::string compliance_skipped;
  s.write_case_report = [&](const DiagnosisResult& d, const std::filesystem::path&) {
    for (const auto& c : d.candidates)
      if (c.label == "machine_compliance") compliance_skipped = c.skip_reason;
  };
  s.blank_test = true;
  const auto r = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s,
                                       job.run_dir / "blank");
  ASSERT_EQ(r.cases.size(), 1u);
  const auto& c = r.cases.front();
  EXPECT_EQ(c.corrected_by, "blank test");
  EXPECT_EQ(c.diagnosed, "none") << c.verdict;
  EXPECT_TRUE(c.correct);
  EXPECT_NEAR(c.fitted_value, 1e-6, 0.02e-6);  // the blank fit's 2 % bar
  EXPECT_TRUE(c.recovered);
  EXPECT_EQ(compliance_skipped, "the data are corrected for it: every test's blank run was fitted and its frame travel subtracted");
  EXPECT_TRUE(read_instron_csv(job.run_dir / "blank" / "machine_compliance" / "blank.csv").synthetic);
  EXPECT_NE(r.summary_table().find("| machine_compliance (blank test) | none | yes |"), std::string::npos) << r.summary_table();

  s.blank_test = false;
  const auto control = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s,
                                             job.run_dir / "no_blank");
  ASSERT_EQ(control.cases.size(), 1u);
  EXPECT_EQ(control.cases.front().corrected_by, "");
  EXPECT_NE(control.cases.front().diagnosed, "none") << control.cases.front().verdict;
  EXPECT_EQ(compliance_skipped, "");
}

TEST(EngineEffects, ShapeIsNoCandidateForALevelledBedAndSaysWhy) {
  // Clumps fill by mass; a job whose tests are levelled (no sample mass) cannot run them, and
  // the diagnosis skips the candidate with this reason instead of stopping at its first fill.
  TestCase levelled;
  levelled.name = "specimen_1";
  levelled.scenario = base_scenario();
  levelled.scenario.sample_mass_kg = 0;
  const Effect& shape = diagnosis::find_effect("particle_shape");
  EXPECT_EQ(shape.cannot_run({levelled}),
            "clumps fill by mass, and test 'specimen_1' has no sample_mass_kg (a levelled bed would cut them apart)");
  TestCase weighed = levelled;
  weighed.scenario.sample_mass_kg = 0.26;
  EXPECT_EQ(shape.cannot_run({weighed}), "");
  EXPECT_EQ(diagnosis::find_effect("wall_friction").cannot_run({levelled}), "");
}
