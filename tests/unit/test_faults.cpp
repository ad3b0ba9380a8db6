// Faults a day-long calibration meets, each on a small LIGGGHTS fit through the CLI (the
// CI-scale oedometer, G and mu_s free, about 20 s): LIGGGHTS crashing, hanging, printing ERROR:,
// losing atoms or writing NaN at random points (tests/data/fake_liggghts/faulty.sh runs the real
// LIGGGHTS and fails at the runs and moments each test draws), the orchestrator killed with
// SIGKILL and restarted, a run folder whose disk fills or turns read-only. Each time the run is
// classified, the fit goes on or stops with a clear message, and after a restart no finished
// run is lost or run again and the result equals an uninterrupted run's.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <regex>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "common/calib_fit_process.hpp"
#include "core/hash.hpp"
#include "core/text_file.hpp"

namespace fs = std::filesystem;
using namespace graincal::test_fit;

namespace {

const fs::path kData = GRAINCAL_TEST_DATA;
const fs::path kRoot = fs::temp_directory_path() / "graincal-faults";
// A CI-scale compression takes 2-6 s with two at once; a hung one is stopped at this limit.
constexpr int kTimeLimitS = 15;

std::string job_text(const fs::path& run_dir) {
  CiScaleJob job{"faults", "liggghts", run_dir.string(), (kRoot / "lab.csv").string()};
  job.packing_seeds = "[2]";
  job.wall_time_limit_s = kTimeLimitS;
  job.max_evaluations = 4;
  return ci_scale_job_toml(job);
}

// Holds an exclusive lock on `path` while alive: tests that share a folder under kRoot take
// turns (ctest may run them at once).
class FileLock {
 public:
  explicit FileLock(const fs::path& path) : fd_(::open(path.c_str(), O_RDWR | O_CREAT, 0644)) { ::flock(fd_, LOCK_EX); }
  ~FileLock() { ::close(fd_); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

// The lab: the oedometer at G = 11 MPa, mu_s = 0.6 on packing seed 11, which the fit never fills
// (native kernel, synthetic).
void ensure_lab() {
  fs::create_directories(kRoot);
  FileLock lock(kRoot / "lab.lock");
  if (fs::exists(kRoot / "lab.csv")) return;
  const std::string synth = fmt::format(
      "{} synth {} --engine native --seed 11 --noise-seed 11 --set particle.shear_modulus_pa=11e6 "
      "--set particle_particle.static_friction=0.6 --out {} --work {} > {} 2>&1",
      GRAINCAL_CALIB_EXE, (kData / "ci_scale" / "scenario.toml").string(), (kRoot / "lab.tmp.csv").string(),
      (kRoot / "synth").string(), (kRoot / "synth.log").string());
  ASSERT_EQ(std::system(synth.c_str()), 0) << graincal::read_text_file(kRoot / "synth.log");
  fs::rename(kRoot / "lab.tmp.csv", kRoot / "lab.csv");
}

// A fit's folder: job.toml with its runs under run_dir (default: runs/ beside it).
fs::path fresh_fit(const fs::path& dir, const fs::path& run_dir = {}) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "job.toml") << job_text(run_dir.empty() ? dir / "runs" : run_dir);
  return dir;
}

// What faulty.sh needs: a folder with `liggghts` in it for PATH, the plan, its state and log.
struct FakeLiggghts {
  fs::path bin, state, log;
  std::string plan;
};

FakeLiggghts make_fake(const fs::path& dir, const std::string& plan) {
  FakeLiggghts f{dir / "bin", dir / "state", dir / "faults.log", plan};
  fs::create_directories(f.bin);
  fs::create_directories(f.state);
  fs::remove(f.bin / "liggghts");
  fs::create_symlink(fs::absolute(kData / "fake_liggghts" / "faulty.sh"), f.bin / "liggghts");
  return f;
}

// `calib fit job.toml` in `dir` in the background (output in dir/fit.log); with a fake,
// LIGGGHTS is faulty.sh.
std::vector<std::string> fake_environment(const FakeLiggghts& fake) {
  return {"PATH=" + fake.bin.string() + ":" + std::getenv("PATH"), "GRAINCAL_REAL_LIGGGHTS=/usr/bin/liggghts",
          "GRAINCAL_FAULT_PLAN=" + fake.plan, "GRAINCAL_FAULT_STATE=" + fake.state.string(),
          "GRAINCAL_FAULT_LOG=" + fake.log.string()};
}

pid_t start_fit(const fs::path& dir, const FakeLiggghts* fake = nullptr) {
  return start_calib_fit(dir, fake ? fake_environment(*fake) : std::vector<std::string>{});
}

std::string fit_log(const fs::path& dir) { return graincal::read_text_file(dir / "fit.log"); }

nlohmann::json result_of(const fs::path& run_dir) {
  return nlohmann::json::parse(graincal::read_text_file(run_dir / "result" / "result.json"));
}

// The uninterrupted fit with the real LIGGGHTS that the faulty ones must end equal to; made
// once per build of calib (its folder is named by the binary's hash).
fs::path clean_run_dir() {
  ensure_lab();
  const fs::path dir = kRoot / ("clean-" + graincal::hash_hex(graincal::read_text_file(GRAINCAL_CALIB_EXE)));
  FileLock lock(kRoot / "clean.lock");
  if (!fs::exists(dir / "runs" / "result" / "result.json")) {
    fresh_fit(dir);
    EXPECT_EQ(wait_for(start_fit(dir)), 0) << fit_log(dir);
  }
  return dir / "runs";
}

void expect_same_result(const nlohmann::json& a, const nlohmann::json& b) {
  EXPECT_EQ(a["parameters"], b["parameters"]);
  EXPECT_EQ(a["objective"], b["objective"]);
  ASSERT_EQ(a["history"].size(), b["history"].size());
  for (std::size_t k = 0; k < a["history"].size(); ++k) {
    EXPECT_EQ(a["history"][k]["parameters"], b["history"][k]["parameters"]) << "evaluation " << k;
    EXPECT_EQ(a["history"][k]["simulations"], b["history"][k]["simulations"]) << "evaluation " << k;
    EXPECT_EQ(a["history"][k]["objective"], b["history"][k]["objective"]) << "evaluation " << k;
    EXPECT_EQ(a["history"][k]["failed"], b["history"][k]["failed"]) << "evaluation " << k;
  }
}

// "N:KIND:MS ..." for faulty.sh: each kind at a distinct deck number drawn from [first, last],
// after a delay of 0.2-2.5 s into the real run (compressions take 2-6 s here).
std::string draw_plan(std::mt19937& rng, const std::vector<std::string>& kinds, int first, int last) {
  std::vector<int> runs;
  for (int n = first; n <= last; ++n) runs.push_back(n);
  std::shuffle(runs.begin(), runs.end(), rng);
  std::uniform_int_distribution<int> delay_ms(200, 2500);
  std::string plan;
  for (std::size_t k = 0; k < kinds.size(); ++k)
    plan += fmt::format("{}{}:{}:{}", k ? " " : "", runs[k], kinds[k], delay_ms(rng));
  return plan;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

}  // namespace

// A crash (SIGSEGV) and a hang at random runs and moments: each is named and run again, and
// the fit ends with the clean fit's result, bit for bit (LIGGGHTS is deterministic serially).
TEST(Faults, CrashesAndHangsAreTriedAgainAndTheFitEqualsACleanOne) {
  const fs::path clean = clean_run_dir();
  std::mt19937 rng(std::random_device{}());
  const fs::path dir = fresh_fit(kRoot / "transient");
  // Deck 1 is the fill, and the fit runs six decks in all. A simulation (its fill and its
  // compression) is tried once more, so the two faults must not meet in one: the hang goes to
  // decks 4-6, which a retry after a crashed fill (the first simulations' decks 2-3) never takes.
  std::string plan = draw_plan(rng, {"hang"}, 4, 6);
  do {
    const std::string crash = draw_plan(rng, {"crash"}, 1, 6);
    if (crash.substr(0, 2) != plan.substr(0, 2)) plan += " " + crash;
  } while (plan.find("crash") == std::string::npos);
  const FakeLiggghts fake = make_fake(dir, plan);
  std::cout << "    plan: " << fake.plan << "\n";
  ASSERT_EQ(wait_for(start_fit(dir, &fake)), 0) << fit_log(dir);
  const std::string log = fit_log(dir);
  EXPECT_EQ(count(log, "failed (crashed: LIGGGHTS was killed by signal 11 in "), 1u) << log;
  // At least: a real run on a machine busy enough to pass the limit is tried again too.
  EXPECT_GE(count(log, fmt::format("failed (timeout: LIGGGHTS did not finish within {} s in ", kTimeLimitS)), 1u) << log;
  EXPECT_GE(count(log, "trying it again (1 of 1)"), 2u) << log;
  EXPECT_EQ(count(log, "FAILED"), 0u) << log;
  expect_same_result(result_of(clean), result_of(dir / "runs"));
  // Both faults happened, and each of those decks then ran to its end.
  const std::string faults = graincal::read_text_file(fake.log);
  EXPECT_EQ(count(faults, " crash\n"), 1u) << faults;
  EXPECT_EQ(count(faults, " hang\n"), 1u) << faults;
  EXPECT_GE(count(faults, " ok\n"), 6u) << faults;
}

// ERROR:, lost atoms and NaN at random runs: each is classified, the fit goes on with those
// points scored as failed, and the same fit SIGKILLed three times at random moments and
// restarted ends with the uninterrupted faulty fit's result, having finished no run twice.
TEST(Faults, EngineErrorsAreClassifiedAndAKilledFitResumesToTheSameResult) {
  ensure_lab();
  std::mt19937 rng(std::random_device{}());
  const fs::path straight = fresh_fit(kRoot / "errors-straight");
  const FakeLiggghts fake = make_fake(straight, draw_plan(rng, {"error", "lost", "nan"}, 2, 6));
  std::cout << "    plan: " << fake.plan << "\n";
  const auto t0 = std::chrono::steady_clock::now();
  wait_for(start_fit(straight, &fake));
  const double straight_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string log = fit_log(straight);
  ASSERT_TRUE(fs::exists(straight / "runs" / "result" / "result.json")) << log;
  EXPECT_EQ(count(log, "FAILED (engine_error): ERROR: Fix wall/gran: fault injected (tests/data/fake_liggghts/faulty.sh) (in "), 1u) << log;
  EXPECT_EQ(count(log, "FAILED (lost_atoms): ERROR: Lost atoms: original 98 current 97 (../thermo.cpp:398) (in "), 1u) << log;
  EXPECT_EQ(count(log, "FAILED (nan): NaN in the LIGGGHTS output (the time step is too large or grains blew apart) (in "), 1u)
      << log;
  EXPECT_GE(count(log, "run failed, calibration goes on: d40 seed 2 replicate 0: "), 3u) << log;
  EXPECT_EQ(count(log, "trying it again"), 0u) << log;  // what LIGGGHTS says of a deck comes again

  // The killed fit meets the same faulty decks (the state the straight fit left).
  const fs::path killed = fresh_fit(kRoot / "errors-killed");
  const FakeLiggghts same_faults{fake.bin, fake.state, killed / "faults.log", ""};
  EXPECT_GE(kill_at_random_moments(killed, fake_environment(same_faults), rng, straight_s, 3), 1);
  const std::size_t finished_before_last = finished_count(fit_log(killed));
  std::cout << "    " << finished_before_last << " runs finished before the last restart; straight fit " << straight_s
            << " s\n";
  EXPECT_GT(finished_before_last, 0u) << "the kills left nothing for a restart to keep";
  wait_for(start_fit(killed, &same_faults));
  ASSERT_TRUE(fs::exists(killed / "runs" / "result" / "result.json")) << fit_log(killed);
  expect_same_result(result_of(straight / "runs"), result_of(killed / "runs"));
  const auto straight_runs = finished_runs(log), killed_runs = finished_runs(fit_log(killed));
  EXPECT_EQ(straight_runs.size(), killed_runs.size());
  for (const auto& [key, n] : killed_runs) {
    EXPECT_EQ(n, 1) << "simulation " << key << " finished " << n << " times";
    EXPECT_TRUE(straight_runs.count(key)) << key;
  }
}

namespace {

// A tmpfs of `size` mounted at `dir` for the test's life (mounting needs root, as in CI).
class SmallDisk {
 public:
  SmallDisk(fs::path dir, const std::string& size) : dir_(std::move(dir)) {
    ::umount2(dir_.c_str(), MNT_DETACH);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, ("size=" + size).c_str()) != 0) problem_ = std::strerror(errno);
  }
  ~SmallDisk() {
    if (problem_.empty()) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  const std::string& problem() const { return problem_; }
  bool remount(unsigned long flags, const std::string& size) {
    return ::mount(nullptr, dir_.c_str(), nullptr, MS_REMOUNT | flags, ("size=" + size).c_str()) == 0;
  }

 private:
  fs::path dir_;
  std::string problem_;
};

const std::regex kStopMessage(
    R"(error: stopped: the run folder \S+ cannot take more files: (.*)\. Free space \(or make it writable\) and run the same command again: finished simulations are kept)");

// Why the fit in `dir` stopped, from its log's stop message ("" when there is none).
std::string stop_reason(const fs::path& dir) {
  const std::string log = fit_log(dir);
  std::smatch m;
  return std::regex_search(log, m, kStopMessage) ? m[1].str() : "";
}

// The runs, across all processes, that finished: each once, and those of the clean fit.
void expect_each_run_once(const fs::path& dir, const fs::path& clean_run_dir) {
  const auto runs = finished_runs(fit_log(dir));
  const auto clean = finished_runs(fit_log(clean_run_dir.parent_path()));
  EXPECT_EQ(runs.size(), clean.size());
  for (const auto& [key, n] : runs) {
    EXPECT_EQ(n, 1) << "simulation " << key << " finished " << n << " times";
    EXPECT_TRUE(clean.count(key)) << key;
  }
}

}  // namespace

// The run folder on a 3 MiB disk: the fit stops with the message (exit 75) once the disk is
// full, nothing cached is damaged, and with room again the same command finishes the fit.
TEST(Faults, AFullDiskStopsTheFitWithAClearMessageAndARestartFinishesIt) {
  const fs::path clean = clean_run_dir();
  const fs::path dir = fresh_fit(kRoot / "full-disk", kRoot / "full-disk-mount" / "runs");
  SmallDisk disk(kRoot / "full-disk-mount", "3m");
  if (!disk.problem().empty()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): " << disk.problem();
  EXPECT_EQ(wait_for(start_fit(dir)), 75) << fit_log(dir);
  const std::string reason = stop_reason(dir);
  EXPECT_TRUE(std::regex_match(reason, std::regex(R"(its file system is full \(0\.\d\d MiB free\))")) ||
              std::regex_match(reason, std::regex(R"(writing \S+: No space left on device)")))
      << fit_log(dir);
  EXPECT_LT(finished_runs(fit_log(dir)).size(), 6u) << "the disk did not fill";
  ASSERT_TRUE(disk.remount(0, "64m"));
  EXPECT_EQ(wait_for(start_fit(dir)), 0) << fit_log(dir);
  expect_same_result(result_of(clean), result_of(kRoot / "full-disk-mount" / "runs"));
  expect_each_run_once(dir, clean);
}

// The run folder turns read-only while runs are under way (the fit is frozen with SIGSTOP at a
// random moment until its LIGGGHTS runs have ended and the disk could be remounted read-only):
// the fit stops with the message, and once writable again the same command finishes it.
TEST(Faults, AReadOnlyRunFolderStopsTheFitAndARestartFinishesIt) {
  const fs::path clean = clean_run_dir();
  const fs::path dir = fresh_fit(kRoot / "read-only", kRoot / "read-only-mount" / "runs");
  SmallDisk disk(kRoot / "read-only-mount", "64m");
  if (!disk.problem().empty()) GTEST_SKIP() << "cannot mount a small tmpfs here (needs root): " << disk.problem();
  std::mt19937 rng(std::random_device{}());
  const int runs_before = std::uniform_int_distribution<int>(1, 4)(rng);
  const pid_t pid = start_fit(dir);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (static_cast<int>(finished_runs(fit_log(dir)).size()) < runs_before && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  kill(pid, SIGSTOP);
  bool read_only = false;
  while (!read_only && std::chrono::steady_clock::now() < deadline) {
    read_only = disk.remount(MS_RDONLY, "64m");  // EBUSY while a run still writes
    if (!read_only) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  kill(pid, SIGCONT);
  ASSERT_TRUE(read_only) << "could not remount read-only";
  std::cout << "    read-only after " << runs_before << " finished runs\n";
  EXPECT_EQ(wait_for(pid), 75) << fit_log(dir);
  EXPECT_EQ(stop_reason(dir), "its file system is read-only") << fit_log(dir);
  // A restart on the still read-only folder stops at once, with the same words.
  ASSERT_TRUE(disk.remount(MS_RDONLY, "64m"));
  EXPECT_EQ(wait_for(start_fit(dir)), 75);
  EXPECT_EQ(count(fit_log(dir), "its file system is read-only. Free space"), 2u) << fit_log(dir);
  ASSERT_TRUE(disk.remount(0, "64m"));
  EXPECT_EQ(wait_for(start_fit(dir)), 0) << fit_log(dir);
  expect_same_result(result_of(clean), result_of(kRoot / "read-only-mount" / "runs"));
  expect_each_run_once(dir, clean);
}
