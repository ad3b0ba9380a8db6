// CI-scale parameter recovery on LIGGGHTS (a 60 mm cylinder, ~236 grains, ~4 min on 2 cores
// from an empty cache): the truth and the fit share packing seed 1 and its four perturbation
// replicates, so this checks the machinery (deck, run, parse, objective, LM, polish), not
// whether one curve beats packing noise; the full-size test does that (tests/long).
#include "../common/recovery.hpp"

using namespace graincal;
using namespace graincal::recovery_test;

TEST(RecoveryLiggghts, CiScaleSharedSeed) {
  const std::string data = GRAINCAL_TEST_DATA;
  const Recovery r = recover(data + "/ci_recovery/job.toml", data + "/ci_recovery/scenario.toml", {1}, 11e6, 0.5, "ci",
                             /*fresh=*/true);
  // The tolerances: G within 5 %, mu_s within 0.05, from a start a factor 2 away in G.
  EXPECT_NEAR(r.result.parameters[0].value / 11e6, 1.0, 0.05);
  EXPECT_NEAR(r.result.parameters[1].value, 0.5, 0.05);
  // Even with the truth's packing the chaos between perturbed runs leaves mu_s a 95 % interval
  // of about +-0.1 here; the result must say so and contain the truth.
  EXPECT_LE(r.result.parameters[1].lower_95, 0.5);
  EXPECT_GE(r.result.parameters[1].upper_95, 0.5);
}
