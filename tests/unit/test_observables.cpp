#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "analysis/observables.hpp"

using namespace graincal;

namespace {

constexpr double pi = std::numbers::pi;

Oedometer cylinder() {
  Oedometer o;
  o.diameter_m = 0.1;
  o.fill_height_m = 0.06;
  return o;
}

// Appends samples on the straight segment from the curve's last point to (d, f), in n steps.
void line_to(Curve& curve, double d_m, double f_n, int n) {
  const double d0 = curve.displacement_m.back(), f0 = curve.force_n.back();
  for (int i = 1; i <= n; ++i) {
    curve.displacement_m.push_back(d0 + (d_m - d0) * i / n);
    curve.force_n.push_back(f0 + (f_n - f0) * i / n);
  }
}

// Linear loading 0 -> (2 mm, 800 N); unloading first steeply to (1.9 mm, 560 N), i.e. the
// top 30 % of the force drop at 2400 N/mm, then to (1.5 mm, 0 N) at 1400 N/mm.
// Piecewise linear, so every observable below is exact up to rounding (tolerance 1e-9
// relative; trapezoids are exact on straight segments).
Curve bilinear_curve() {
  Curve c;
  c.displacement_m = {0};
  c.force_n = {0};
  line_to(c, 2e-3, 800, 20);
  line_to(c, 1.9e-3, 560, 10);
  line_to(c, 1.5e-3, 0, 40);
  return c;
}

}  // namespace

TEST(Observables, CurveObservablesOfAKnownBilinearCurve) {
  const Curve c = bilinear_curve();
  const Oedometer o = cylinder();
  const double area = pi * 0.1 * 0.1 / 4, height = 0.06;
  const double rel = 1e-9;

  // 410 N lies between samples (every 40 N): interpolated to 410 / 400 mm.
  EXPECT_NEAR(displacement_at_force_m(c, 410), 1.025e-3, rel * 1e-3);
  EXPECT_NEAR(strain_at_force(c, o, 410), 1.025e-3 / height, rel);
  EXPECT_TRUE(std::isnan(displacement_at_force_m(c, 900)));  // never reached

  const double secant = (800 / area) / (2e-3 / height);
  EXPECT_NEAR(secant_modulus_pa(c, o), secant, rel * secant);

  // d sigma / d eps over the top 30 % = (2400 N/mm) H / A; the whole branch would differ.
  const double unloading = 2.4e6 * height / area;
  EXPECT_NEAR(unloading_modulus_pa(c, o), unloading, rel * unloading);
  EXPECT_LT(unloading_modulus_pa(c, o, 1.0), 0.9 * unloading);

  EXPECT_NEAR(residual_strain(c, o), 1.5e-3 / height, rel);
  // Loading work 1/2 800 N 2 mm = 0.8 J; unloading returns 1/2 0.4 mm 560 N + 0.1 mm
  // (560 + 800)/2 N = 0.18 J: loop 0.62 J.
  EXPECT_NEAR(hysteresis_area_j(c), 0.62, rel);
}

TEST(Observables, ConstrainedToYoungsModulusMatchesIsotropicElasticity) {
  // E = M (1 + nu)(1 - 2 nu)/(1 - nu) with nu = k/(1+k); limits k = 0 (nu = 0, E = M) and
  // k = 1 (nu = 1/2, incompressible, E = 0).
  const double m = 1e7;
  EXPECT_DOUBLE_EQ(youngs_from_constrained_modulus_pa(m, 0), m);
  EXPECT_NEAR(youngs_from_constrained_modulus_pa(m, 1), 0, 1e-9 * m);
  const double nu = 0.3, k = nu / (1 - nu);
  EXPECT_NEAR(youngs_from_constrained_modulus_pa(m, k), m * (1 + nu) * (1 - 2 * nu) / (1 - nu), 1e-9 * m);
}

namespace {

// An isotropic linear elastic bed (E = 5 MPa, nu = 0.3) compressed in steps of 0.05 mm from
// H0 = 60 mm: each step adds d sigma_z = M dv / H_mid with M = E (1 - nu)/((1 + nu)(1 - 2 nu)),
// and sigma_lateral = K sigma_z with K = nu / (1 - nu). The base carries 80 %.
constexpr double youngs = 5e6, poisson = 0.3;
constexpr double lateral_k = poisson / (1 - poisson);

TimeSeries elastic_loading(const Oedometer& o) {
  const double constrained = youngs * (1 - poisson) / ((1 + poisson) * (1 - 2 * poisson));
  const double area = pi * o.diameter_m * o.diameter_m / 4;
  TimeSeries s;
  double z = 0.06, sigma = 0;
  for (int i = 0; i <= 20; ++i) {
    if (i > 0) {
      const double z_next = z - 0.05e-3;
      sigma += constrained * (z - z_next) / (0.5 * (z + z_next));
      z = z_next;
    }
    s.time_s.push_back(0.01 * i);
    s.stage.push_back(static_cast<int>(i == 0 ? Stage::preload : Stage::loading));
    s.piston_z_m.push_back(z);
    s.piston_force_n.push_back(sigma * area);
    s.base_force_n.push_back(0.8 * sigma * area);
    s.wall_radial_force_n.push_back(lateral_k * sigma * pi * o.diameter_m * z);
  }
  return s;
}

}  // namespace

TEST(Observables, IncrementalModulusRecoversTheElasticModulus) {
  const Oedometer o = cylinder();
  const TimeSeries s = elastic_loading(o);
  const std::vector<double> e = incremental_youngs_modulus_pa(s, o, Stage::loading);
  ASSERT_EQ(e.size(), 19u);  // row 0 is preload: 20 loading rows, 19 steps
  for (double value : e) EXPECT_NEAR(value, youngs, 1e-7 * youngs);  // rounding of differences
  EXPECT_TRUE(incremental_youngs_modulus_pa(s, o, Stage::unloading).empty());

  EXPECT_NEAR(lateral_pressure_ratio_at_peak(s, o), lateral_k, 1e-12);
  EXPECT_NEAR(base_to_piston_force_ratio_at_peak(s), 0.8, 1e-12);

  const Curve c = compression_curve(s);
  ASSERT_EQ(c.size(), 20u);
  EXPECT_DOUBLE_EQ(c.displacement_m.front(), 0);
  EXPECT_NEAR(c.displacement_m.back(), 19 * 0.05e-3, 1e-12);
}

TEST(Observables, FillDensityAndPorosity) {
  // 0.3 kg in a 0.1 m x 0.06 m bed: rho_b = 0.3 / (pi 0.05^2 0.06) = 636.62 kg/m3;
  // particles of 1100 kg/m3 give porosity 1 - 636.62/1100 = 0.42125.
  SimulationResult r;
  r.particle_mass_kg = 0.3;
  r.bed_height_after_fill_m = 0.06;
  const Oedometer o = cylinder();
  const double bulk = 0.3 / (pi * 0.05 * 0.05 * 0.06);
  EXPECT_NEAR(bulk_density_after_fill_kg_m3(r, o), bulk, 1e-9 * bulk);
  EXPECT_NEAR(bulk, 636.62, 0.01);
  EXPECT_NEAR(porosity_after_fill(r, o, 1100), 1 - bulk / 1100, 1e-12);
  r.bed_height_after_fill_m = 0.05;  // a lower bed is denser
  EXPECT_NEAR(bulk_density_after_fill_kg_m3(r, o), bulk * 0.06 / 0.05, 1e-9 * bulk);
}
