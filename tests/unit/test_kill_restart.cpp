// A calibration killed with SIGKILL at random moments and restarted each time ends with the
// result of one uninterrupted run, and its run folder holds no more simulations than that
// run's: no finished simulation is lost or run twice. The CLI runs a CI-scale fit on the native
// kernel (deterministic, a fraction of a second a simulation), so that the kills land in the fill, in
// compressions, between evaluations and in the uncertainty step alike.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/calib_fit_process.hpp"
#include "core/text_file.hpp"

namespace fs = std::filesystem;
using namespace graincal::test_fit;

namespace {

const fs::path kData = GRAINCAL_TEST_DATA;

// The CI-scale oedometer on the native kernel, G and mu_s free.
void write_job(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "job.toml") << ci_scale_job_toml(
      {"kill-restart", "native", "runs", (dir / "lab.csv").string()});
}

pid_t start_fit(const fs::path& dir) { return start_calib_fit(dir); }

std::size_t simulation_folders(const fs::path& run_dir) {
  std::size_t n = 0;
  if (fs::exists(run_dir / "sims"))
    for (const auto& entry : fs::directory_iterator(run_dir / "sims"))
      if (fs::exists(entry.path() / "result.json")) ++n;
  return n;
}

// "simulation <key> done" lines of a fit log: one per simulation a process finished running
// (cache hits print none; no run fails here).
std::size_t finished_simulations(const std::string& log) { return finished_count(log); }

nlohmann::json result_of(const fs::path& dir) {
  return nlohmann::json::parse(graincal::read_text_file(dir / "runs" / "result" / "result.json"));
}

}  // namespace

TEST(KillRestart, RandomSigkillsThenRestartsEndWithTheUninterruptedResult) {
  const fs::path root = fs::temp_directory_path() / "graincal-kill-restart";
  fs::remove_all(root);
  const fs::path straight = root / "straight", killed = root / "killed";
  write_job(straight);
  write_job(killed);
  // The lab: the same oedometer at G = 11 MPa, mu_s = 0.6 on packing seed 11, which the fit never fills.
  const std::string synth = fmt::format(
      "{} synth {} --engine native --seed 11 --noise-seed 11 --set particle.shear_modulus_pa=11e6 "
      "--set particle_particle.static_friction=0.6 --out {} --work {} > {} 2>&1",
      GRAINCAL_CALIB_EXE, (kData / "ci_scale" / "scenario.toml").string(), (straight / "lab.csv").string(),
      (root / "synth").string(), (root / "synth.log").string());
  ASSERT_EQ(std::system(synth.c_str()), 0) << graincal::read_text_file(root / "synth.log");
  fs::copy_file(straight / "lab.csv", killed / "lab.csv");

  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_EQ(wait_for(start_fit(straight)), 0) << graincal::read_text_file(straight / "fit.log");
  const double straight_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // Four kills at random moments (calib_fit_process.hpp), each restart going on from the folder
  // the last one left.
  std::mt19937 rng(20261218);
  const int kills = kill_at_random_moments(killed, {}, rng, straight_s, 4);
  const std::size_t finished_before_last = finished_simulations(graincal::read_text_file(killed / "fit.log"));
  ASSERT_EQ(wait_for(start_fit(killed)), 0) << graincal::read_text_file(killed / "fit.log");
  EXPECT_GE(kills, 3);

  const nlohmann::json a = result_of(straight), b = result_of(killed);
  EXPECT_EQ(a["parameters"], b["parameters"]);
  EXPECT_EQ(a["objective"], b["objective"]);
  EXPECT_EQ(a["history"].size(), b["history"].size());
  // Every simulation the uninterrupted run finished is in the killed run's folder once: a
  // simulation cut short leaves no result and is run again, a finished one is never rerun.
  EXPECT_EQ(simulation_folders(straight / "runs"), simulation_folders(killed / "runs"));
  EXPECT_EQ(b["simulations_run"].get<int>() + b["cache_hits"].get<int>(),
            a["simulations_run"].get<int>() + a["cache_hits"].get<int>());
  // The killed processes together finished no more simulations than the uninterrupted one:
  // none twice. A kill that lands after a simulation's result is written and before its
  // "done" line is logged loses that line (the restart reads the result back), at most one per
  // simulation running at once (the job's parallel_runs, 2) per kill: seen once in the
  // sanitizer run, 17 lines of 18 after 4 kills. The kills left work for the last restart, and
  // it resumed after some.
  const std::size_t total = static_cast<std::size_t>(a["simulations_run"].get<int>());
  EXPECT_EQ(finished_simulations(graincal::read_text_file(straight / "fit.log")), total);
  const std::size_t finished_killed = finished_simulations(graincal::read_text_file(killed / "fit.log"));
  EXPECT_LE(finished_killed, total);
  EXPECT_GE(finished_killed + 2 * static_cast<std::size_t>(kills), total);
  std::cout << fmt::format("    {} kills; {} of {} simulations finished before the last restart; uninterrupted {:.1f} s\n",
                           kills, finished_before_last, total, straight_s);
  EXPECT_GT(finished_before_last, 0u);
  EXPECT_LT(finished_before_last, total);
}
