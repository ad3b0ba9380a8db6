// The diagnosis self-check on real engines (ctest -L long; hours on LIGGGHTS). Each case
// plants one effect at its example value in synthetic Instron data of the CI-scale
// oedometer, diagnoses with it withheld and must name it; the null case must stay null.
// GRAINCAL_SELFCHECK_EFFECTS=a,b limits the cases; GRAINCAL_SELFCHECK_EVALUATIONS sets the
// per-fit budget (default 8).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "diagnosis/progress_lines.hpp"
#include "report/diagnosis_report.hpp"
#include "study/engine_diagnosis.hpp"
#include "evaluate/engines.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

CalibrationJob ci_job(const std::string& engine) {
  CalibrationJob job;
  job.name = "selfcheck-" + engine;
  job.engine = engine;
  job.parallel_runs = 2;
  job.packing_seeds = {2, 3};  // seed 1 fails in the native fill at this scale
  job.run_dir = std::filesystem::temp_directory_path() / ("graincal_long_selfcheck_" + engine);
  TestCase t;
  t.name = "d40";
  t.scenario = load_scenario_file(std::string(GRAINCAL_TEST_DATA) + "/ci_scale/scenario.toml");
  job.tests = {t};
  job.free = {{"shear_modulus_pa", {"particle.shear_modulus_pa"}, 2e6, 60e6, 11e6, Scale::log},
              {"static_friction", {"particle_particle.static_friction"}, 0.1, 1.0, 0.6, Scale::linear}};
  return job;
}

// The per-fit budget from GRAINCAL_SELFCHECK_EVALUATIONS (default 8) and the planted cases
// from GRAINCAL_SELFCHECK_EFFECTS=a,b (default `effects`; empty: every supported effect).
EngineSelfCheckSettings settings_from_environment(std::vector<std::string> effects) {
  EngineSelfCheckSettings s;
  const char* evals = std::getenv("GRAINCAL_SELFCHECK_EVALUATIONS");
  s.diagnosis = dem_diagnosis_profile(evals ? std::atoi(evals) : 8);
  static ProgressLines progress_lines([](const std::string& line) { std::cerr << line << "\n"; });
  s.diagnosis.observer = &progress_lines;
  s.write_case_report = [](const DiagnosisResult& d, const std::filesystem::path& dir) { write_report(d, dir); };
  s.effects = std::move(effects);
  if (const char* e = std::getenv("GRAINCAL_SELFCHECK_EFFECTS")) {
    s.effects.clear();
    std::stringstream list(e);
    for (std::string item; std::getline(list, item, ',');) s.effects.push_back(item);
  }
  return s;
}

void run(const std::string& engine_name) {
  const CalibrationJob job = ci_job(engine_name);
  const auto engine = make_engine(job.engine, 1, job.run_dir);
  ProgressBoard board(std::cerr);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs, &board);
  EngineSelfCheckSettings s = settings_from_environment({});
  s.command = "graincal_long_tests --gtest_filter=EngineSelfCheck." + engine_name;
  const auto r = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s,
                                       job.run_dir / "selfcheck");
  std::cout << r.confusion_table() << "\n" << r.summary_table() << "\n"
            << evaluator.simulations_run() << " simulations, " << evaluator.cache_hits() << " from cache\n";
  EXPECT_EQ(r.correct(), r.cases.size());
}

}  // namespace

TEST(EngineSelfCheck, native) { run("native"); }
TEST(EngineSelfCheck, liggghts) { run("liggghts"); }

// CI scale on the native engine (about 100 grains, ~1 s a run; 40-80 s for the whole diagnosis
// on 2 shared cores; here and not in tests/unit because it is not robust yet under the DEM
// budget: `calib diagnose` from the LM fit's optimum ranked compliance first, this path from
// the truth ranked it first but short of 'explains' with 12 evaluations per fit, and third
// with 20): compliance planted in synthetic Instron data must be ranked first and
// explain the gap. The lab and the model share packing seed 2, as the CI recovery job does,
// so that the packing noise (5-7 % of the peak at this scale over seeds) does not hide a
// compliance of 1.5e-6 m/N (0.14 mm at 95 N, ~6 % of the 2.4 mm peak displacement).
// (Seed 1 fails in the native fill at this scale: "cannot place a particle".)
TEST(EngineSelfCheck, NativeCiScaleComplianceIsRankedFirst) {
  CalibrationJob job = ci_job("native");
  job.name = "ci-compliance";
  job.packing_seeds = {2};
  job.run_dir = std::filesystem::temp_directory_path() / "graincal_unit_native_diagnose";
  std::filesystem::remove_all(job.run_dir);
  const auto engine = make_engine("native", 1, job.run_dir);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs);
  EngineSelfCheckSettings s;
  s.diagnosis = dem_diagnosis_profile(20);
  s.effects = {"machine_compliance"};
  s.include_null = false;
  s.synthetic_seed = 2;
  s.planted_values = {{"compliance", 1.5e-6}};
  const auto r = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s,
                                       job.run_dir / "selfcheck");
  ASSERT_EQ(r.cases.size(), 1u);
  const auto& c = r.cases.front();
  EXPECT_EQ(c.diagnosed, "machine_compliance") << c.verdict;
  // Measured: 34 % of the total gap (all of the gap in excess of the band); 20 % leaves room
  // for the budget's BOBYQA path and fails when compliance does not help at all.
  EXPECT_GT(c.gap_reduction, 0.2) << c.verdict;
  const auto csv = read_instron_csv(job.run_dir / "selfcheck" / "machine_compliance" / "d40.csv");
  EXPECT_TRUE(csv.synthetic);  // labelled, with the command that made it
}

namespace {

// The 60 mm recovery cylinder, about 230 grains of 50 g (98 grains in the 40 mm one scatter by
// +-13 % in displacement from a 0.1 um perturbation alone), filled by mass (clumps cannot be
// levelled). Lab and model share packing seed 1, as the CI recovery does: the self-check tests
// whether the diagnosis names a planted effect, not whether one curve can beat packing noise.
CalibrationJob liggghts_60mm_job() {
  CalibrationJob job = ci_job("liggghts");
  job.name = "selfcheck-liggghts-60mm";
  job.packing_seeds = {1};
  job.run_dir = std::filesystem::temp_directory_path() / "graincal_long_selfcheck_liggghts_60mm";
  job.tests.front().name = "d60";
  job.tests.front().scenario = load_scenario_file(std::string(GRAINCAL_TEST_DATA) + "/ci_recovery/scenario.toml");
  job.tests.front().scenario.sample_mass_kg = 0.05;
  job.tests.front().scenario.numerics.perturbation_replicates = 2;  // half the recovery's 4: ~200 runs a case
  return job;
}

// Runs the planted cases of `s` on `job` (cache in the job's run folder, reports under
// <run_dir>/<folder>), prints the tables and checks the issue's bar: the planted effect
// diagnosed, closing >= 70 % of the total gap; the null case not flagged.
void run_liggghts_self_check(const CalibrationJob& job, EngineSelfCheckSettings s, const std::string& folder) {
  const auto engine = make_engine(job.engine, 1, job.run_dir);
  ProgressBoard board(std::cerr);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs, &board);
  s.synthetic_seed = 1;
  // Compliance 1e-6 m/N is 0.22 mm at 225 N, ~8 % of the 50 g bed's peak displacement;
  // GRAINCAL_SELFCHECK_COMPLIANCE (m/N) plants another: the detection limit.
  s.planted_values = {{"compliance", 1e-6}};
  if (const char* c = std::getenv("GRAINCAL_SELFCHECK_COMPLIANCE")) s.planted_values["compliance"] = std::atof(c);
  // An instrumented oedometer: side-wall K and a base load cell, besides the weighed sample's
  // bulk density. With the piston curve alone the baseline refit absorbs wall friction into
  // mu_s and G (it was diagnosed 'none').
  s.measure_wall_forces = true;
  const auto r = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s,
                                       job.run_dir / folder);
  std::cout << r.confusion_table() << "\n" << r.summary_table() << "\n"
            << evaluator.simulations_run() << " simulations, " << evaluator.cache_hits() << " from cache\n";
  EXPECT_EQ(r.correct(), r.cases.size());
  for (const auto& c : r.cases)
    if (c.planted != "none") {
      EXPECT_GE(c.gap_reduction, 0.7) << c.planted << ": " << c.verdict;
    }
}

}  // namespace

// The issue's LIGGGHTS self-check on one test: effects 1 (contact plasticity), 2 (particle-wall
// friction), 3 (3-sphere clumps) and 5 (machine compliance), plus the null case. Planted values
// are sized so that each effect moves this bed's curve by more than the chaos between perturbed
// runs (~1 %): compliance 1e-6 m/N is 0.22 mm at 225 N, ~8 % of the peak displacement.
// GRAINCAL_SELFCHECK_EFFECTS and GRAINCAL_SELFCHECK_EVALUATIONS as above;
// GRAINCAL_SELFCHECK_COMPLIANCE (m/N) plants another compliance: the detection limit.
TEST(EngineSelfCheck, LiggghtsIssueEffects) {
  EngineSelfCheckSettings s = settings_from_environment({"contact_plasticity", "wall_friction", "particle_shape", "machine_compliance"});
  s.command = "graincal_long_tests --gtest_filter=EngineSelfCheck.LiggghtsIssueEffects";
  run_liggghts_self_check(liggghts_60mm_job(), s, "selfcheck");
}

// Effect 5 the way a lab separates a series spring from the sample: two fill heights in the
// same cylinder (50 g and 25 g, the same target force). The bed's travel scales with its
// height, the machine's does not (1e-6 m/N is 0.22 mm at 225 N: ~8 % of the 50 g bed's peak
// travel, ~14 % of the 25 g bed's). Measured (see the closing note of issue 5): the 25 g bed is
// about 25 mm (three grain diameters) thick, and its chaos flags the null case (K +2.4 bands);
// kept as the case for a thicker second bed, which the 80 mm cylinder barely holds here.
TEST(EngineSelfCheck, LiggghtsComplianceTwoFillHeights) {
  CalibrationJob job = liggghts_60mm_job();
  job.name = "selfcheck-liggghts-60mm-two-heights";
  TestCase thin = job.tests.front();
  thin.name = "d60_25g";
  thin.scenario.sample_mass_kg = 0.025;
  thin.scenario.apparatus.fill_height_m = 0.020;  // nominal; the lab measures where the bed settles
  job.tests.push_back(thin);
  EngineSelfCheckSettings s = settings_from_environment({"machine_compliance"});
  s.command = "graincal_long_tests --gtest_filter=EngineSelfCheck.LiggghtsComplianceTwoFillHeights";
  run_liggghts_self_check(job, s, "selfcheck-two-heights");
}
