// The rate-convergence check (study/rate_check) on the native kernel at CI scale: the 40 mm
// self-check job (tests/data/selfcheck/ci40.toml, about 100 spheres), eight packings. A
// preload 8 times the job's (x160) keeps the curve well inside the packing band; 32 times (x640,
// the piston at 0.27 m/s) rams the bed and moves it by more than the band; a loading 8 times
// faster passes, and so does the combination, which the check runs before advising it.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.hpp"
#include "evaluate/engines.hpp"
#include "evaluate/evaluator.hpp"
#include "io/config.hpp"
#include "study/rate_check.hpp"

using namespace graincal;

namespace {

const std::string kJob = std::string(GRAINCAL_TEST_DATA) + "/selfcheck/ci40.toml";

CalibrationJob ci40_job(const std::string& folder) {
  CalibrationJob job = load_job_file(kJob);
  job.engine = "native";
  job.run_dir = std::filesystem::temp_directory_path() / folder;
  return job;
}

}  // namespace

TEST(RateCheck, PassesWhatStaysInTheBandAndRejectsARammedBed) {
  const CalibrationJob job = ci40_job("graincal-rate-check");
  std::filesystem::remove_all(job.run_dir);
  const auto engine = make_engine(job.engine, 1, job.run_dir);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs);
  RateCheckSettings settings;
  settings.seeds = 8;
  settings.preload_factors = {32, 8};  // sorted by the check
  settings.loading_factors = {8};
  const RateCheckResult r = check_rates(job, evaluator, settings);
  ASSERT_EQ(r.rows.size(), 4u);
  // The job's seeds first, then the next numbers.
  EXPECT_EQ(r.seeds, (std::vector<std::uint32_t>{2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(r.baseline.shift_rms_m, 0.0);  // the baseline against itself
  EXPECT_GT(r.band_rms_m, 0.0);
  // Measured at 8e2aaa4+: x160 0.11 of the band, x640 1.93, loading x8 0.08, both 0.17. The
  // bars are the check's own tolerance (0.5) on both sides: a half-band margin each way.
  const RateCheckRow& preload8 = r.rows[0];
  const RateCheckRow& preload32 = r.rows[1];
  const RateCheckRow& loading8 = r.rows[2];
  const RateCheckRow& both = r.rows[3];
  EXPECT_EQ(preload8.preload_speedup, 160);
  EXPECT_TRUE(preload8.passes) << preload8.shift_rms_m / r.band_rms_m;
  EXPECT_EQ(preload32.preload_speedup, 640);
  EXPECT_FALSE(preload32.passes);
  EXPECT_GT(preload32.shift_rms_m, r.band_rms_m);
  EXPECT_TRUE(loading8.passes) << loading8.shift_rms_m / r.band_rms_m;
  EXPECT_TRUE(both.confirmation);
  EXPECT_TRUE(both.passes) << both.shift_rms_m / r.band_rms_m;
  EXPECT_EQ(r.recommended_preload_speedup, 160);
  EXPECT_DOUBLE_EQ(r.recommended_piston_speedup, 2.4 * 8);
  EXPECT_EQ(r.recommended_approach_speedup, 0.0);  // the job approaches at the preload speed
  // Faster stages take fewer steps, and the saving reported is the confirmed run's.
  EXPECT_LT(both.mean_steps, preload8.mean_steps);
  EXPECT_NEAR(r.steps_saved_fraction, 1 - both.mean_steps / r.baseline.mean_steps, 1e-12);
}

TEST(RateCheck, KeepsTheApproachAtTheJobsSpeedWhenThePreloadGetsFaster) {
  // calib init's full-size job: preload x32, approach 6.25 (the loading speed, x200 of the
  // preload speed). A preload 8 times faster keeps the approach at x200: 0.78 of the new
  // preload speed, so the approach runs at the preload's (1); twice faster: 3.125.
  EXPECT_DOUBLE_EQ(approach_speedup_for(6.25, 32, 256), 1.0);
  EXPECT_DOUBLE_EQ(approach_speedup_for(6.25, 32, 64), 3.125);
  EXPECT_DOUBLE_EQ(approach_speedup_for(6.25, 32, 32), 6.25);
  EXPECT_EQ(approach_speedup_for(0, 32, 256), 0.0);  // no fast approach stays none
}

TEST(RateCheck, RefusesSettingsItCannotUse) {
  const CalibrationJob job = ci40_job("graincal-rate-check-errors");
  const auto engine = make_engine(job.engine, 1, job.run_dir);
  Evaluator evaluator(*engine, job.run_dir, 1);
  const auto message = [&](RateCheckSettings settings) {
    try {
      check_rates(job, evaluator, settings);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  RateCheckSettings one_seed;
  one_seed.seeds = 1;
  EXPECT_EQ(message(one_seed), "rate check: the packing band needs at least two packing seeds");
  RateCheckSettings slower;
  slower.preload_factors = {0.5};
  EXPECT_EQ(message(slower), "rate check: a speed-up factor must be at least 1, not 0.5");
  RateCheckSettings no_test;
  no_test.test = 3;
  EXPECT_EQ(message(no_test), "rate check: there is no test 4 (the job has 1)");
}
