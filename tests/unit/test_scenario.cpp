#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "core/scenario.hpp"

using namespace graincal;

TEST(Scenario, RayleighTimeMatchesSeedFormulaForSunflower) {
  // Sunflower Table 1: G = 11 MPa, nu = 0.4, rho = 759 kg/m3; R = 4 mm.
  // T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) = 1.1083e-4 s by hand.
  ElasticMaterial sunflower{"sunflower", 11e6, 0.4, 759};
  EXPECT_NEAR(rayleigh_time_s(sunflower, 0.004), 1.1083e-4, 1e-7);
}

// The 3-sphere clump volume r^3 [4 pi - (pi/6)(3 + a)(3 - a)^2] at its two analytic limits:
// a = 1, three coincident spheres (one sphere); a = 3, three spheres just touching (three
// spheres). LIGGGHTS's Monte Carlo volume is checked against it in test_liggghts_runs.
TEST(Clumps, VolumeFactorAtItsAnalyticLimitsAndTheMemberRadius) {
  EXPECT_NEAR(clump_volume_factor(1.0), 4.0 / 3.0 * std::numbers::pi, 1e-12);
  EXPECT_NEAR(clump_volume_factor(3.0), 4.0 * std::numbers::pi, 1e-12);
  SizeDistribution d;
  d.radius_m = {0.004};
  d.mass_fraction = {1};
  EXPECT_DOUBLE_EQ(d.member_radius_factor(), 1.0);  // spheres
  d.clump_aspect_ratio = 1.6;
  const double r = d.member_radius_factor() * 0.004;
  EXPECT_NEAR(r * r * r * clump_volume_factor(1.6), 4.0 / 3.0 * std::numbers::pi * 0.004 * 0.004 * 0.004, 1e-18);
  EXPECT_LT(d.min_contact_radius_m(), 0.004);
}
