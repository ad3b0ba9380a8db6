// The fit machinery on an analytic stand-in engine: recovery, resume without reruns, and a
// calibration that goes on when runs fail.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "analytic_engine.hpp"
#include "study/calibration.hpp"
#include "analysis/synthetic.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

// A job on the config tests' files, its measurement made by the analytic engine at truth.
CalibrationJob analytic_job(const fs::path& dir, double g_truth, double mu_truth) {
  CalibrationJob job = load_job_file(std::string(GRAINCAL_TEST_DATA) + "/config/good_job.toml");
  job.run_dir = dir;
  job.packing_seeds = {1};
  Scenario truth = job.tests[0].scenario;
  truth.material.particle.shear_modulus_pa = g_truth;
  truth.material.particle_particle.static_friction = mu_truth;
  fakes::AnalyticEngine engine;
  const auto r = engine.run(truth, dir, {});
  job.tests[0].measured = laboratory_curve(*r, truth);
  job.free[0].start = 2 * g_truth;  // a factor 2 away
  job.free[1].start = 0.3;
  job.optimizer.max_evaluations = 40;
  return job;
}

struct Quiet {
  std::ostringstream sink;
  ProgressBoard board{sink, 1e9};
};

}  // namespace

TEST(FitPipeline, LeastSquaresAndRegressionRecoverAnalyticTruthFromAFactorTwoAway) {
  for (const std::string algorithm : {"lm", "regression"}) {
    SCOPED_TRACE(algorithm);
    const fs::path dir = fs::temp_directory_path() / ("graincal-test-recovery-" + algorithm);
    fs::remove_all(dir);
    CalibrationJob job = analytic_job(dir, 11e6, 0.5);
    job.optimizer.algorithm = algorithm;
    fakes::AnalyticEngine engine;
    Quiet q;
    Evaluator evaluator(engine, dir, 2, &q.board);
    const CalibrationResult r = calibrate(job, evaluator, q.board);
    // Noise-free model and data: recovery is limited by the stopping rule and by binning the
    // 600-row curves onto the force grid, which leaves an nrmse of about 1e-3; the regression's
    // linear model over its last box (+-0.08 of the unit box) adds the curve's curvature, whose
    // bias is below 1 % in G (numerics/regression_search.hpp).
    EXPECT_NEAR(r.parameters[0].value / 11e6, 1.0, 0.01);
    EXPECT_NEAR(r.parameters[1].value, 0.5, 0.01);
    EXPECT_LT(r.best.nrmse, 5e-3);
    EXPECT_TRUE(r.optimization.polished);  // the estimate is the regression's minimiser, run last
    EXPECT_TRUE(r.parameters[0].identifiable);
    EXPECT_LE(r.parameters[0].lower_95, r.parameters[0].value);
    EXPECT_GE(r.parameters[0].upper_95, r.parameters[0].value);
    EXPECT_TRUE(r.warnings.empty());  // the truth lies inside the bounds: no estimate at a bound
  }
}

TEST(FitPipeline, SecondRunResumesFromTheCacheWithoutRerunningAnySimulation) {
  const fs::path dir = fs::temp_directory_path() / "graincal-test-resume";
  fs::remove_all(dir);
  CalibrationJob job = analytic_job(dir, 11e6, 0.5);
  job.optimizer.max_evaluations = 8;  // "killed" after 8 evaluations
  Quiet q;
  fakes::AnalyticEngine first;
  int first_path = 0;  // the first run's optimizer evaluations before its closing regression point
  {
    Evaluator evaluator(first, dir, 2, &q.board);
    const CalibrationResult r = calibrate(job, evaluator, q.board);
    first_path = r.optimization.evaluations - (r.optimization.polished ? 1 : 0);
  }
  const int first_runs = first.runs;
  EXPECT_GE(first_path, 5);  // start, two differences, two damped trials
  job.optimizer.max_evaluations = 20;  // the resumed job goes further
  fakes::AnalyticEngine second;
  Evaluator evaluator(second, dir, 2, &q.board);
  const CalibrationResult r = calibrate(job, evaluator, q.board);
  // The optimizer replays the same path: the first run's evaluations come from the cache.
  EXPECT_GE(r.cache_hits, first_path);
  EXPECT_GT(first_runs, 0);
  EXPECT_EQ(second.runs + r.cache_hits, static_cast<int>(r.history.size()));
  EXPECT_LT(second.runs, static_cast<int>(r.history.size()));
}

TEST(FitPipeline, OneBatchHoldingAScenarioTwiceRunsItOnce) {
  const fs::path dir = fs::temp_directory_path() / "graincal-test-duplicate";
  fs::remove_all(dir);
  const CalibrationJob job = analytic_job(dir, 11e6, 0.5);
  fakes::AnalyticEngine engine;
  engine.run_time = std::chrono::milliseconds(300);  // both workers would be inside run() at once
  Evaluator evaluator(engine, dir, 2);
  const Scenario s = job.tests[0].scenario;
  const auto outcomes = evaluator.run_all({s, s});
  EXPECT_EQ(engine.runs, 1);
  ASSERT_TRUE(outcomes[0].result && outcomes[1].result);
  EXPECT_NE(outcomes[0].from_cache, outcomes[1].from_cache);
}

TEST(FitPipeline, FailedRunsAreReportedAndTheCalibrationGoesOn) {
  const fs::path dir = fs::temp_directory_path() / "graincal-test-failures";
  fs::remove_all(dir);
  const CalibrationJob job = analytic_job(dir, 11e6, 0.5);
  fakes::AnalyticEngine engine;
  // Stiff grains "lose atoms": the start (22 MPa) and everything above 16 MPa fail.
  engine.fails_when = [](const Scenario& s) { return s.material.particle.shear_modulus_pa > 16e6; };
  Quiet q;
  Evaluator evaluator(engine, dir, 2, &q.board);
  const CalibrationResult r = calibrate(job, evaluator, q.board);
  ASSERT_FALSE(r.history.empty());
  EXPECT_TRUE(r.history.front().failed);
  EXPECT_EQ(r.history.front().objective, FitProblem::kFailurePenalty);
  EXPECT_EQ(r.history.front().failures.at(0), "d100 seed 1 replicate 0: ERROR: Lost atoms (analytic stand-in) (lost_atoms)");
  EXPECT_NE(q.sink.str().find("run failed, calibration goes on"), std::string::npos);
  // The failure is cached too: the same point is not run again.
  EXPECT_TRUE(fs::exists(evaluator.folder_of(r.history.front().simulation_keys.front()) / "failure.json"));
}

// A fit whose truth lies outside the bounds ends on a bound and says so, naming the parameter
// and what to do; result.json carries the warning.
TEST(FitPipeline, AFitThatEndsAtABoundSaysSo) {
  const fs::path dir = fs::temp_directory_path() / "graincal-test-at-bound";
  fs::remove_all(dir);
  CalibrationJob job = analytic_job(dir, 11e6, 0.5);
  job.free[1].lower = 0.6;  // the truth, 0.5, lies below
  job.free[1].start = 0.7;
  fakes::AnalyticEngine engine;
  Quiet q;
  Evaluator evaluator(engine, dir, 2, &q.board);
  const CalibrationResult r = calibrate(job, evaluator, q.board);
  EXPECT_FALSE(r.parameters[0].at_bound);
  ASSERT_TRUE(r.parameters[1].at_bound) << r.parameters[1].value;
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings.front(),
            "static_friction ended at its lower bound 0.6: the fit stopped on the bound, not at an optimum inside it; "
            "widen the bound if the value is plausible, or run `calib diagnose` to see whether an effect the model "
            "lacks pulls it there");
}
