// Parameter recovery at full size on LIGGGHTS (label long: minutes): truth on seeds 101-103
// (three lab fills), fit on seeds 1-3 (what real data are). The CI-scale recovery, which
// shares the truth's seed, is tests/unit/test_recovery_liggghts_ci.cpp.
#include "../common/recovery.hpp"

using namespace graincal;
using namespace graincal::recovery_test;

TEST(RecoveryLiggghts, FullSizeUnseenSeeds) {
  const std::string src = GRAINCAL_SOURCE_DIR;
  // Three replicate fills of the "lab" (seeds 101-103; the fit uses 1-3): one curve carries
  // packing noise worth about +-0.1 in mu_s at this size (the residual strain scatters by
  // ~15 % over fills, and lowering mu_s by 0.2 raises it by ~37 %; LIGGGHTS notes).
  const Recovery r = recover(src + "/tests/data/full_size/job.toml", src + "/data/examples/sunflower/scenario.toml",
                             {101, 102, 103}, 11e6, 0.6, "full");
  const auto& g = r.result.parameters[0];
  const auto& mu = r.result.parameters[1];
  EXPECT_NEAR(g.value / 11e6, 1.0, 0.10);
  EXPECT_NEAR(mu.value, 0.6, 0.05);
  EXPECT_LE(g.lower_95, 11e6);
  EXPECT_GE(g.upper_95, 11e6);
  EXPECT_LE(mu.lower_95, 0.6);
  EXPECT_GE(mu.upper_95, 0.6);
}
