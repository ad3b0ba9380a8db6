// The diagnosis self-check on real engines (ctest -L long; hours on LIGGGHTS). Each case
// plants one effect in synthetic Instron data, diagnoses with it withheld and must name it;
// the null case must stay null. The jobs are tests/data/selfcheck/*.toml: their [diagnosis]
// tables set the budget and the planted cases (docs/job-reference.md), their [[free]] starts
// are the synthetic lab's truth.
#include <gtest/gtest.h>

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

void run(const std::string& engine_name) {
  const auto r = run_self_check(selfcheck_job("ci40.toml", engine_name, "graincal_long_selfcheck_" + engine_name),
                                "graincal_long_tests --gtest_filter=EngineSelfCheck." + engine_name);
  EXPECT_EQ(r.correct(), r.cases.size());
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

}  // namespace

TEST(EngineSelfCheck, native) { run("native"); }
TEST(EngineSelfCheck, liggghts) { run("liggghts"); }

// CI scale on the native engine (about 100 grains, ~1 s a run): compliance planted in
// synthetic Instron data must be ranked first and explain the gap. Here and not in tests/unit
// because it is not robust under the DEM budget (docs/decisions/0002-dem-diagnosis-profile.md).
TEST(EngineSelfCheck, NativeCiScaleComplianceIsRankedFirst) {
  const CalibrationJob job = selfcheck_job("ci40_compliance.toml", "native", "graincal_unit_native_diagnose");
  std::filesystem::remove_all(job.run_dir);
  const auto r = run_self_check(job, "graincal_long_tests --gtest_filter=EngineSelfCheck.NativeCiScaleComplianceIsRankedFirst");
  ASSERT_EQ(r.cases.size(), 1u);
  const auto& c = r.cases.front();
  EXPECT_EQ(c.diagnosed, "machine_compliance") << c.verdict;
  // Measured: 34 % of the total gap (all of the gap in excess of the band); 20 % leaves room
  // for the budget's search and fails when compliance does not help at all.
  EXPECT_GT(c.gap_reduction, 0.2) << c.verdict;
  const auto csv = read_instron_csv(job.run_dir / "selfcheck" / "machine_compliance" / "d40.csv");
  EXPECT_TRUE(csv.synthetic);  // labelled, with the command that made it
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
