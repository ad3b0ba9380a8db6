// Fills shared between native runs (native/fill_cache.hpp): a run that starts from another
// run's fill gives the same bits as one that filled itself, and only runs whose fills are the
// same share one.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "common/small_oedometer.hpp"
#include "evaluate/evaluator.hpp"
#include "native/engine.hpp"
#include "native/fill_cache.hpp"
#include "native/oedometer.hpp"

using namespace graincal;
using graincal::test_scenarios::small_oedometer;
namespace fs = std::filesystem;

namespace {

// Two candidates of one fit: another G and friction, compressed another way.
Scenario candidate(double shear_modulus_pa, double friction) {
  Scenario s = small_oedometer();
  s.material.particle.shear_modulus_pa = shear_modulus_pa;
  s.material.particle_particle.static_friction = friction;
  s.numerics.piston_speedup *= 1.5;
  s.contact_plasticity_ratio = 0.3;
  return s;
}

void expect_same_bits(const SimulationResult& a, const SimulationResult& b) {
  EXPECT_EQ(a.series.time_s, b.series.time_s);
  EXPECT_EQ(a.series.piston_z_m, b.series.piston_z_m);
  EXPECT_EQ(a.series.piston_force_n, b.series.piston_force_n);
  EXPECT_EQ(a.series.base_force_n, b.series.base_force_n);
  EXPECT_EQ(a.series.wall_radial_force_n, b.series.wall_radial_force_n);
  EXPECT_EQ(a.series.kinetic_energy_j, b.series.kinetic_energy_j);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.fill_porosity, b.fill_porosity);
  EXPECT_EQ(a.particle_mass_kg, b.particle_mass_kg);
  EXPECT_EQ(a.max_overlap_ratio, b.max_overlap_ratio);
}

}  // namespace

TEST(NativeFillCache, ARunFromASharedFillEqualsOneThatFilledItself) {
  const Scenario first = small_oedometer(), second = candidate(22e6, 0.7);
  ASSERT_EQ(native::fill_key(first), native::fill_key(second));  // the reference fill: one for both
  native::FillCache fills;
  const SimulationResult shared_first = native::run_oedometer(first, {}, {}, {}, &fills);
  const SimulationResult shared_second = native::run_oedometer(second, {}, {}, {}, &fills);
  EXPECT_EQ(fills.fills_made(), 1);
  EXPECT_EQ(fills.reuses(), 1);
  expect_same_bits(shared_first, native::run_oedometer(first, {}));
  expect_same_bits(shared_second, native::run_oedometer(second, {}));
}

TEST(NativeFillCache, WhatTheFillReadsKeepsFillsApart) {
  const std::string reference = native::fill_key(small_oedometer());
  const auto key_with = [](const std::function<void(Scenario&)>& change) {
    Scenario s = small_oedometer();
    change(s);
    return native::fill_key(s);
  };
  EXPECT_NE(reference, key_with([](Scenario& s) { s.packing_seed = 7; }));
  EXPECT_NE(reference, key_with([](Scenario& s) { s.fill_material.particle.shear_modulus_pa *= 2; }));
  EXPECT_NE(reference, key_with([](Scenario& s) { s.sizes.radius_m[0] *= 1.1; }));
  EXPECT_NE(reference, key_with([](Scenario& s) { s.apparatus.fill_height_m *= 0.9; }));
  EXPECT_NE(reference, key_with([](Scenario& s) { s.sample_mass_kg = 0.05; }));
  EXPECT_NE(reference, key_with([](Scenario& s) { s.numerics.fill.settle_time_s *= 2; }));
  EXPECT_NE(reference, key_with([](Scenario& s) { s.numerics.timestep_rayleigh_fraction = 0.2; }));
  EXPECT_NE(reference, key_with([](Scenario& s) { s.numerics.output_interval_s *= 2; }));
  // Not read by the fill: the same key.
  EXPECT_EQ(reference, key_with([](Scenario& s) { s.protocol.target_force_n *= 2; }));
  EXPECT_EQ(reference, key_with([](Scenario& s) { s.compliance_m_per_n = 1e-6; }));
  EXPECT_EQ(reference, key_with([](Scenario& s) { s.numerics.approach_speedup = 4; }));
}

TEST(NativeFillCache, AFillWithTheCandidateMaterialIsNotShared) {
  Scenario first = small_oedometer(), second = candidate(22e6, 0.7);
  first.numerics.fill.fill_with_reference_material = second.numerics.fill.fill_with_reference_material = false;
  first.fill_material = first.material;
  second.fill_material = second.material;
  native::FillCache fills;
  native::run_oedometer(first, {}, {}, {}, &fills);
  const SimulationResult b = native::run_oedometer(second, {}, {}, {}, &fills);
  EXPECT_EQ(fills.fills_made(), 2);
  expect_same_bits(b, native::run_oedometer(second, {}));
}

// Two runs at once that need one fill: the second waits for the first's.
TEST(NativeFillCache, ParallelRunsOfOneFillMakeItOnce) {
  const native::NativeEngine engine;
  const fs::path dir = fs::temp_directory_path() / "graincal-test-native-fill-cache";
  fs::remove_all(dir);
  Evaluator evaluator(engine, dir, 2);
  const auto outcomes = evaluator.run_all({candidate(8e6, 0.4), candidate(16e6, 0.5)});
  ASSERT_TRUE(outcomes[0].result && outcomes[1].result);
  EXPECT_EQ(engine.fills().fills_made(), 1);
  EXPECT_EQ(engine.fills().reuses(), 1);
  expect_same_bits(*outcomes[1].result, native::run_oedometer(candidate(16e6, 0.5), {}));
}
