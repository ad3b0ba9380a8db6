// Four-parameter identifiability on LIGGGHTS at a synthetic truth (issue 4):
// data/examples/identifiability/ci_shared_seed_mu_s_0.3_four_parameters_with_k.toml, the 60 mm
// CI oedometer at G = 11 MPa, mu_s = 0.3, c_r = 0.6, mu_r = 0.01 with the measured K; the
// "measurement" is synthetic (its CSV header names the command). About 4 min on 2 cores from an
// empty cache (116 runs).
#include <gtest/gtest.h>

#include <iostream>

#include "../common/study.hpp"

using namespace graincal;

TEST(IdentifiabilityLiggghts, ALowFrictionTruthPinsShearModulusAndFriction) {
  const SensitivityReport r = study_test::run_example_study(
      "data/examples/identifiability/ci_shared_seed_mu_s_0.3_four_parameters_with_k.toml",
      "graincal_identifiability_liggghts");
  ASSERT_TRUE(r.identifiability.has_value());
  const auto& id = *r.identifiability;
  ASSERT_EQ(id.parameters.size(), 4u);
  // The requirement: G and mu_s identifiable, on a Fisher matrix whose difference
  // noise (the chaos between perturbed runs) has been removed.
  EXPECT_TRUE(id.parameters[0].identifiable) << id.parameters[0].reason;
  EXPECT_TRUE(id.parameters[1].identifiable) << id.parameters[1].reason;
  // Each profile interval must hold the truth; c_r and mu_r are reported, not asserted.
  const double truth[4] = {11e6, 0.3, 0.6, 0.01};
  ASSERT_EQ(r.profiles.size(), 4u);
  for (std::size_t p = 0; p < 4; ++p) {
    EXPECT_LE(r.profiles[p].lower_physical, truth[p] * (1 + 1e-9)) << r.profiles[p].parameter;
    EXPECT_GE(r.profiles[p].upper_physical, truth[p] * (1 - 1e-9)) << r.profiles[p].parameter;
  }
  for (std::size_t p = 0; p < 4; ++p)
    std::cout << r.profiles[p].parameter << ": " << (id.parameters[p].identifiable ? "identifiable" : "NOT PINNED")
              << ", 95 % [" << r.profiles[p].lower_physical << ", " << r.profiles[p].upper_physical
              << "], difference noise " << id.parameters[p].difference_noise_share << "\n";
}
