#include <gtest/gtest.h>

#include <cmath>

#include "core/scenario.hpp"

using namespace graincal;

TEST(Scenario, RayleighTimeMatchesSeedFormulaForSunflower) {
  // Sunflower Table 1: G = 11 MPa, nu = 0.4, rho = 759 kg/m3; R = 4 mm.
  // T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766) = 1.1083e-4 s by hand.
  ElasticMaterial sunflower{"sunflower", 11e6, 0.4, 759};
  EXPECT_NEAR(rayleigh_time_s(sunflower, 0.004), 1.1083e-4, 1e-7);
}
