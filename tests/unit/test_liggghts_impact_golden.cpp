// The golden single-contact cases of test_native_impact_golden.cpp, run on LIGGGHTS 3.8
// through liggghts::run_impact: each case file is one test, checked against the file's
// analytic [expected] values (the same tolerances as the native kernel) and against the
// native kernel (verify::kEngineAgreement, 0.5 %). Each deck runs in well under 2 s (one or
// two atoms), hence the unit label. Skipped only where no liggghts executable is installed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>

#include "liggghts/impact_deck.hpp"
#include "native/impact.hpp"
#include "verify/impact_golden.hpp"

using namespace graincal;

namespace {

// Cases where LIGGGHTS is known to differ from the analytic values and the native kernel. Listed
// here, a case must keep failing: once it passes, its entry must go. (sliding_coulomb_cap was
// here until its start was traced to LIGGGHTS's set-up pass; see that case's file.)
const std::set<std::string> kKnownDifferences = {};

bool liggghts_installed() { return std::system("command -v liggghts > /dev/null 2>&1") == 0; }

class LiggghtsImpactGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(LiggghtsImpactGolden, MatchesReferenceAndNative) {
  if (!liggghts_installed()) GTEST_SKIP() << "liggghts is not installed";
  const verify::GoldenCase gc = verify::load_golden_case(verify::golden_impact_dir() / (GetParam() + ".toml"));
  const auto dir = std::filesystem::temp_directory_path() / ("graincal-impact-" + GetParam());
  const auto result = liggghts::run_impact(gc.input, dir);
  ASSERT_TRUE(result) << result.error().message;
  const auto ligg = verify::measure_impact(gc.input, *result);
  const bool known = kKnownDifferences.count(GetParam()) > 0;
  const auto checks = verify::check_golden(gc, ligg);
  bool all_pass = true;
  for (const auto& c : checks) {
    std::printf("    liggghts %-28s measured %.6g  %s %.6g  rel.error %.2e (tol %.1e)\n", c.quantity.c_str(),
                c.measured, c.kind.c_str(), c.reference, c.rel_error, c.tolerance);
    if (!known) {
      EXPECT_TRUE(c.pass) << c.quantity << ": measured " << c.measured << ", " << c.kind << " " << c.reference;
    }
    all_pass = all_pass && c.pass;
  }
  EXPECT_GT(checks.size(), 0u);
  const auto native_measured = verify::measure_impact(gc.input, native::simulate_impact(gc.input));
  for (const auto& d : verify::compare_engines(gc, ligg, native_measured)) {
    std::printf("    engines  %-28s liggghts %.8g  native %.8g  rel.diff %.2e (tol %.1e)\n", d.quantity.c_str(), d.a,
                d.b, d.rel_difference, verify::kEngineAgreement);
    if (!known) {
      EXPECT_TRUE(d.pass) << d.quantity << ": liggghts " << d.a << ", native " << d.b;
    }
    all_pass = all_pass && d.pass;
  }
  if (known) {
    EXPECT_FALSE(all_pass) << GetParam() << " now passes: remove it from kKnownDifferences";
  }
  std::filesystem::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Golden, LiggghtsImpactGolden, ::testing::ValuesIn(verify::golden_impact_cases()),
                         [](const auto& case_info) { return case_info.param; });

}  // namespace
