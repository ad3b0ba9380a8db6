// The lateral pressure ratio K (core/wall_pressure.hpp) and its residual in the objective.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analytic_engine.hpp"
#include "core/wall_pressure.hpp"
#include "analysis/objective.hpp"
#include "analysis/synthetic.hpp"

using namespace graincal;

namespace {

// Rows of a loading whose side wall carries sigma_h = k sigma_v at bed height h, and whose
// base carries base_share of the piston force.
void add_row(TimeSeries& t, Stage stage, double force_n, double h, double k, const Oedometer& a,
             double base_share = 1.0) {
  const double sigma_v = force_n / (std::numbers::pi * a.diameter_m * a.diameter_m / 4);
  t.time_s.push_back(static_cast<double>(t.size()));
  t.stage.push_back(static_cast<int>(stage));
  t.piston_z_m.push_back(h);
  t.piston_force_n.push_back(force_n);
  t.base_force_n.push_back(base_share * force_n);
  t.wall_vertical_force_n.push_back(0);
  t.wall_radial_force_n.push_back(k * sigma_v * std::numbers::pi * a.diameter_m * h);
  t.kinetic_energy_j.push_back(0);
  t.bed_height_m.push_back(h);
}

}  // namespace

TEST(WallPressure, RatioOverTheUpperHalfOfTheLoading) {
  Oedometer a;
  a.diameter_m = 0.1;
  TimeSeries t;
  // Seating and the lower half carry other ratios, which must not count; so must unloading.
  add_row(t, Stage::preload, 100, 0.040, 0.9, a);
  add_row(t, Stage::loading, 300, 0.039, 0.9, a);
  for (double f : {400.0, 500.0, 600.0, 785.0}) add_row(t, Stage::loading, f, 0.0385 - f * 1e-6, 0.42, a);
  add_row(t, Stage::unloading, 500, 0.038, 0.7, a);
  // Every counted row has K = 0.42, so the force-weighted mean is 0.42 to rounding.
  EXPECT_NEAR(lateral_pressure_ratio_loading(t, a), 0.42, 1e-12);
  EXPECT_TRUE(std::isnan(lateral_pressure_ratio_loading(TimeSeries{}, a)));
}

TEST(WallPressure, BaseShareOverTheUpperHalfOfTheLoading) {
  Oedometer a;
  a.diameter_m = 0.1;
  TimeSeries t;
  add_row(t, Stage::preload, 100, 0.040, 0.4, a, 0.95);
  add_row(t, Stage::loading, 300, 0.039, 0.4, a, 0.9);  // below half the peak: not counted
  for (double f : {400.0, 500.0, 600.0, 785.0}) add_row(t, Stage::loading, f, 0.0385, 0.4, a, 0.61);
  add_row(t, Stage::unloading, 500, 0.038, 0.4, a, 1.2);
  EXPECT_NEAR(base_to_piston_ratio_loading(t), 0.61, 1e-12);
  EXPECT_TRUE(std::isnan(base_to_piston_ratio_loading(TimeSeries{})));
}

TEST(WallPressure, AMeasuredRatioAddsOneRelativeResidual) {
  fakes::AnalyticEngine engine;
  TestCase test;
  test.name = "d100";
  test.scenario.apparatus = {0.1, 0.08, 0.04};
  test.scenario.material.particle.shear_modulus_pa = 11e6;
  test.scenario.material.particle_particle.static_friction = 0.5;
  const SimulationResult r = *engine.run(test.scenario, {}, {});
  test.measured = laboratory_curve(r, test.scenario);
  ObjectiveSettings settings;
  const ObjectiveValue without = evaluate_objective({test}, {{r}}, settings);
  const double k_sim = lateral_pressure_ratio_loading(r.series, test.scenario.apparatus);
  test.measured_lateral_pressure_ratio = 0.8 * k_sim;  // the model reads 25 % high
  settings.lateral_pressure_ratio_weight = 4.0;
  const ObjectiveValue with = evaluate_objective({test}, {{r}}, settings);
  ASSERT_EQ(with.residuals.size(), without.residuals.size() + 1);
  // sqrt(w) (K_sim - K) / K = 2 * 0.25.
  EXPECT_NEAR(with.residuals.back(), 0.5, 1e-12);
  EXPECT_NEAR(with.value - without.value, 0.25, 1e-12);
  ASSERT_EQ(with.tests.front().scalars.size(), 1u);
  EXPECT_EQ(with.tests.front().scalars.front().name, "lateral_pressure_ratio");
  EXPECT_NEAR(with.tests.front().scalars.front().simulated, k_sim, 1e-15);

  // A measured base/piston ratio adds a second one: the model's base carries 10 % less.
  const double b_sim = base_to_piston_ratio_loading(r.series);
  test.measured_base_to_piston_ratio = b_sim / 0.9;
  const ObjectiveValue both = evaluate_objective({test}, {{r}}, settings);
  ASSERT_EQ(both.residuals.size(), with.residuals.size() + 1);
  EXPECT_EQ(both.scalar_residuals, (std::vector<std::size_t>{with.residuals.size() - 1, with.residuals.size()}));
  EXPECT_NEAR(both.residuals.back(), -0.1, 1e-12);  // weight 1: (b_sim - b) / b
  EXPECT_EQ(both.tests.front().scalars.back().name, "base_to_piston_ratio");
}
