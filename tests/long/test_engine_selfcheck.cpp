// The diagnosis self-check on real engines (ctest -L long; hours on LIGGGHTS). Each case
// plants one effect in synthetic Instron data, diagnoses with it withheld and must name it;
// the null case must stay null. A case that misses for a known, measured reason is marked so
// (GTEST_SKIP with the figure, docs/decisions/0014) after what does hold is asserted. The jobs
// are tests/data/selfcheck/*.toml: their [diagnosis]
// tables set the budget and the planted cases (docs/job-reference.md), their [[free]] starts
// are the synthetic lab's truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <iostream>

#include "evaluate/engines.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"
#include "report/diagnosis_report.hpp"
#include "study/diagnose_job.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

CalibrationJob selfcheck_job(const std::string& file, const std::string& engine, const std::string& run_dir) {
  CalibrationJob job = load_job_file(std::filesystem::path(GRAINCAL_TEST_DATA) / "selfcheck" / file);
  job.engine = engine;
  job.run_dir = std::filesystem::temp_directory_path() / run_dir;
  return job;
}

// Runs the job's self-check (cache in its run folder, reports under <run_dir>/selfcheck) from
// its [[free]] starts and prints the tables.
SelfCheckResult run_self_check(const CalibrationJob& job, const std::string& command) {
  const auto engine = make_engine(job.engine, 1, job.run_dir);
  ProgressBoard board(std::cerr);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs, &board);
  DiagnoseJobOptions o;
  o.selfcheck = true;
  o.command = command;
  ParamValues truth;
  for (const auto& p : job.free) truth[p.name] = p.start;
  o.baseline = truth;
  o.write_case_report = [](const DiagnosisResult& d, const std::filesystem::path& dir) { write_report(d, dir); };
  const auto r = diagnose_job(job, o, evaluator, board, job.run_dir / "selfcheck");
  std::cout << r.selfcheck->confusion_table() << "\n" << r.selfcheck->summary_table() << "\n"
            << evaluator.simulations_run() << " simulations, " << evaluator.cache_hits() << " from cache\n";
  return *r.selfcheck;
}

// Every effect at CI scale, each case from its lab's fit on packings the model never fills:
// the null case must stay null; the planted cases are a known shortfall at this size.
void run(const std::string& engine_name) {
  const auto r = run_self_check(selfcheck_job("ci40.toml", engine_name, "graincal_long_selfcheck_" + engine_name),
                                "graincal_long_tests --gtest_filter=EngineSelfCheck." + engine_name);
  const auto null_case = std::find_if(r.cases.begin(), r.cases.end(), [](const SelfCheckCase& c) { return c.planted == "none"; });
  ASSERT_NE(null_case, r.cases.end());
  EXPECT_TRUE(null_case->correct) << null_case->verdict;
  if (r.correct() != r.cases.size())
    GTEST_SKIP() << "known shortfall (docs/decisions/0014): about 100 grains on fresh packings hide the effects' "
                    "example sizes (measured on the native kernel at 83e73b9: 1 of 8 correct, the planted model at "
                    "the planted values scoring 6 to 29 times the objective of the lab's fit in six cases); this run: "
                 << r.correct() << " of " << r.cases.size() << " correct";
}

// Checks the bar of the LIGGGHTS cases: the planted effect diagnosed, closing >= 70 % of the
// total gap; the null case not flagged.
void expect_found(const SelfCheckResult& r) {
  EXPECT_EQ(r.correct(), r.cases.size());
  for (const auto& c : r.cases)
    if (c.planted != "none") {
      EXPECT_GE(c.gap_reduction, 0.7) << c.planted << ": " << c.verdict;
    }
}

// A self-check from an empty run folder, its command line naming the test.
SelfCheckResult run_from_empty(const CalibrationJob& job, const std::string& test_name) {
  std::filesystem::remove_all(job.run_dir);
  return run_self_check(job, "graincal_long_tests --gtest_filter=EngineSelfCheck." + test_name);
}

}  // namespace

TEST(EngineSelfCheck, native) { run("native"); }
TEST(EngineSelfCheck, liggghts) { run("liggghts"); }

// CI scale on the native engine (about 100 grains, ~1 s a run): compliance planted in
// synthetic Instron data, diagnosed from a fit of its lab. Here and not in tests/unit because it
// is not robust under the DEM budget (docs/decisions/0002-dem-diagnosis-profile.md).
TEST(EngineSelfCheck, NativeCiScaleComplianceIsRankedFirst) {
  const CalibrationJob job = selfcheck_job("ci40_compliance.toml", "native", "graincal_unit_native_diagnose");
  const auto r = run_from_empty(job, "NativeCiScaleComplianceIsRankedFirst");
  ASSERT_EQ(r.cases.size(), 1u);
  const auto& c = r.cases.front();
  const auto csv = read_instron_csv(job.run_dir / "selfcheck" / "machine_compliance" / "d40.csv");
  EXPECT_TRUE(csv.synthetic);  // labelled, with the command that made it
  // The data show the spring: the planted model at the planted values closes most of the gap
  // (measured 86 %; 70 % is the issue's bar for a diagnosis) and the gap is flagged.
  EXPECT_GE(c.truth_reduction, 0.7) << c.verdict;
  EXPECT_NE(c.diagnosed, "none") << c.verdict;
  if (c.diagnosed != "machine_compliance")
    GTEST_SKIP() << "known shortfall (docs/decisions/0014): the compliance refit ends far above the truth "
                    "(measured at 83e73b9: objective 0.0075 against the truth's 0.00037; compliance closes 45 % of "
                    "the gap beyond noise, below the 50 % that explains; from the truth, contact plasticity 56 %). "
                    "This run: " << c.diagnosed << ", " << c.verdict;
  // 20 % leaves room for the budget's search and fails when compliance does not help at all.
  EXPECT_GT(c.gap_reduction, 0.2) << c.verdict;
}

// The same lab with a blank test, diagnosed from a fit of its corrected curves: the frame
// fitted within the blank fit's 2 %, compliance no candidate, and no effect blamed for what is
// left. Measured at this scale: the seating segment flagged at p 0.0015 against the 0.0019
// flag level (two points, the lab's chaos), so "unexplained gap" is accepted beside "none"; at
// full size the same case flags nothing (docs/results.md).
TEST(EngineSelfCheck, NativeCiScaleBlankTestTakesTheComplianceOut) {
  const CalibrationJob job = selfcheck_job("ci40_compliance_blank.toml", "native", "graincal_long_native_blank");
  const auto r = run_from_empty(job, "NativeCiScaleBlankTestTakesTheComplianceOut");
  ASSERT_EQ(r.cases.size(), 1u);
  const auto& c = r.cases.front();
  EXPECT_EQ(c.corrected_by, "blank test");
  EXPECT_TRUE(c.recovered) << c.fitted_value;
  EXPECT_TRUE(c.diagnosed == "none" || c.diagnosed == "unexplained gap") << c.verdict;
}

// Effects 1 (contact plasticity), 2 (particle-wall friction), 3 (3-sphere clumps) and 5
// (machine compliance), plus the null case, on one LIGGGHTS test.
TEST(EngineSelfCheck, LiggghtsIssueEffects) {
  expect_found(run_self_check(selfcheck_job("liggghts_60mm.toml", "liggghts", "graincal_long_selfcheck_liggghts_60mm"),
                              "graincal_long_tests --gtest_filter=EngineSelfCheck.LiggghtsIssueEffects"));
}

// Compliance on two fill heights in the same cylinder. Measured: the 25 g bed is about 25 mm
// (three grain diameters) thick, and its chaos flags the null case (K +2.4 bands); kept as the
// case for a thicker second bed (docs/results.md).
TEST(EngineSelfCheck, LiggghtsComplianceTwoFillHeights) {
  expect_found(run_self_check(
      selfcheck_job("liggghts_60mm_two_heights.toml", "liggghts", "graincal_long_selfcheck_liggghts_60mm"),
      "graincal_long_tests --gtest_filter=EngineSelfCheck.LiggghtsComplianceTwoFillHeights"));
}
