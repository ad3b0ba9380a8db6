// Golden single-contact cases (Chung & Ooi, Granular Matter 13:643-656, 2011): each file in
// tests/golden/impact/*.toml is one test. A file holds the inputs, [expected] values with
// relative [tolerance]s (justified in the file), and optional [lower_bound]/[upper_bound].
// Adding a case is adding a file. The LIGGGHTS twin is test_liggghts_impact_golden.cpp.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "native/impact.hpp"
#include "verify/impact_golden.hpp"

using namespace graincal;

namespace {

class ImpactGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(ImpactGolden, MatchesReference) {
  const verify::GoldenCase gc = verify::load_golden_case(verify::golden_impact_dir() / (GetParam() + ".toml"));
  const auto measured = verify::measure_impact(gc.input, native::simulate_impact(gc.input));
  const auto checks = verify::check_golden(gc, measured);
  for (const auto& c : checks) {
    std::printf("    %-32s measured %.6g  %s %.6g  rel.error %.2e (tol %.1e)\n", c.quantity.c_str(), c.measured,
                c.kind.c_str(), c.reference, c.rel_error, c.tolerance);
    EXPECT_TRUE(c.pass) << c.quantity << ": measured " << c.measured << ", " << c.kind << " " << c.reference;
  }
  EXPECT_GT(checks.size(), 0u) << "a golden file must check something";
}

INSTANTIATE_TEST_SUITE_P(Golden, ImpactGolden, ::testing::ValuesIn(verify::golden_impact_cases()),
                         [](const auto& case_info) { return case_info.param; });

}  // namespace
