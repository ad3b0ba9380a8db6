// The Slurm executor (src/runner/slurm.cpp) against a real single-node Slurm on this machine,
// started by scripts/slurm-local.sh when it is not running (skipped, with the reason, only
// where it cannot start), and the [executor] table's errors (no Slurm needed).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>
#include <thread>

#include "analysis/synthetic.hpp"
#include "core/error.hpp"
#include "core/text_file.hpp"
#include "evaluate/engines.hpp"
#include "evaluate/evaluator.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"
#include "liggghts/engine.hpp"
#include "runner/slurm.hpp"
#include "study/calibration.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

const std::string kData = GRAINCAL_TEST_DATA;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("graincal-test-slurm-" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// "" when a local Slurm answers (started here if need be), else why not.
const std::string& slurm_problem() {
  static const std::string problem = [] {
    const std::string script = std::string(GRAINCAL_SOURCE_DIR) + "/scripts/slurm-local.sh";
    if (std::system((script + " status").c_str()) == 0) return std::string();
    const fs::path log = fs::temp_directory_path() / "graincal-test-slurm-start.txt";
    // The daemons need root: a CI user with password-less sudo gets them that way.
    const std::string start = (geteuid() == 0 ? "" : "sudo -n ") + script + " start > " + log.string() + " 2>&1";
    if (std::system(start.c_str()) == 0) return std::string();
    return "scripts/slurm-local.sh start failed: " + read_text_file(log);
  }();
  return problem;
}

#define REQUIRE_SLURM()                                                        \
  do {                                                                         \
    if (!slurm_problem().empty()) GTEST_SKIP() << "no local Slurm: " << slurm_problem(); \
  } while (0)

std::string job_state(const std::string& id) {
  const fs::path out = fs::temp_directory_path() / "graincal-test-slurm-state.txt";
  std::system(("scontrol show job -o " + id + " > " + out.string() + " 2>&1").c_str());
  std::smatch m;
  const std::string text = read_text_file(out);
  return std::regex_search(text, m, std::regex("JobState=([A-Z_]+)")) ? m[1].str() : "unknown";
}

// The job's state once it is `want`, or the last one seen within 10 s (scancel's CANCELLED
// may follow a moment of COMPLETING).
std::string state_within_10_s(const std::string& id, const std::string& want) {
  std::string state = job_state(id);
  for (int k = 0; k < 100 && state != want; ++k, state = job_state(id))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return state;
}

// The id recorded in a run folder.
std::string recorded_id(const fs::path& dir) {
  const std::string text = read_text_file(dir / kSlurmJobIdFile);
  return text.substr(0, text.find('\n'));
}

ProcessSpec shell_spec(const fs::path& dir, const std::string& command, double limit_s = 60) {
  return ProcessSpec{{"sh", "-c", command}, dir, dir / "screen.txt", limit_s, {}};
}

ExecutorSettings slurm_executor() {
  ExecutorSettings e;
  e.kind = ExecutorSettings::Kind::slurm;
  return e;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

// ---- The batch script and the sbatch command line (no Slurm needed) ----

TEST(SlurmScript, QuotesEveryWordAndRecordsTheExitCode) {
  ProcessSpec spec{{"liggghts", "-in", "it's $HOME"}, "/w", "/w/screen.txt", 90, {{"OMPI_X", "a b'c"}}};
  EXPECT_EQ(slurm_batch_script(spec),
            "#!/bin/sh\n# One run submitted by graincal (src/runner/slurm.cpp).\n"
            "export OMPI_X='a b'\\''c'\n"
            "'liggghts' '-in' 'it'\\''s $HOME'\n"
            "code=$?\necho \"$code\" > slurm_exit_code.tmp && mv slurm_exit_code.tmp slurm_exit_code\nexit \"$code\"\n");
  spec.environment = {{"A;rm", "x"}};
  EXPECT_THROW(slurm_batch_script(spec), ConfigError);
}

TEST(SlurmScript, SbatchCommandCarriesTheOptionsAndRoundsTheLimitUp) {
  SlurmOptions o;
  o.partition = "batch";
  o.account = "lab-7";
  o.tasks_per_run = 2;
  o.extra_args = {"--qos=short", "--exclusive"};
  const ProcessSpec spec{{"liggghts"}, "/w/100%", "/w/100%/screen.txt", 90, {}};
  EXPECT_EQ(sbatch_command(spec, o, "/w/100%/slurm_job.sh"),
            (std::vector<std::string>{"sbatch", "--parsable", "--job-name=graincal", "--chdir=/w/100%",
                                      "--output=/w/100%%/screen.txt", "--open-mode=truncate", "--time=3", "--ntasks=2", "--cpus-per-task=1",
                                      "--partition=batch", "--account=lab-7", "--qos=short", "--exclusive",
                                      "/w/100%/slurm_job.sh"}));
  o.partition = "a b";
  try {
    sbatch_command(spec, o, "x");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "slurm partition: 'a b' is not a Slurm name (1 to 64 of A-Z a-z 0-9 _ . -, starting with a letter or digit)");
  }
}

TEST(SlurmScript, OnlyWhitelistedSbatchOptionsPass) {
  EXPECT_EQ(sbatch_arg_problem("--mem-per-cpu=2G"), std::nullopt);
  EXPECT_EQ(sbatch_arg_problem("--nice=10"), std::nullopt);
  EXPECT_EQ(sbatch_arg_problem("--qos=a;b").value(),
            "'--qos=a;b': 'a;b' is not a Slurm name (1 to 64 of A-Z a-z 0-9 _ . -, starting with a letter or digit)");
  EXPECT_EQ(sbatch_arg_problem("--wrap=rm -rf /").value(),
            "'--wrap=rm -rf /' is not an sbatch option graincal passes on (--qos=NAME, --constraint=NAME, "
            "--reservation=NAME, --mem-per-cpu=N[K|M|G], --mem=N[K|M|G], --exclusive, --nice=N)");
  EXPECT_NE(slurm_name_problem("-x"), std::nullopt);  // would read as an option
  // Options that bypass the job reader are refused when the engine is made, not run by run.
  ExecutorSettings e;
  e.kind = ExecutorSettings::Kind::slurm;
  e.slurm.extra_args = {"--wrap=id"};
  EXPECT_THROW(make_engine("liggghts", 1, fs::temp_directory_path() / "graincal-test-slurm-opts", e), ConfigError);
  EXPECT_NE(slurm_name_problem(std::string(65, 'a')), std::nullopt);
}

TEST(SlurmScript, ReadsScontrolAndSacct) {
  // As scontrol printed it on the local cluster (shortened).
  const auto s = parse_scontrol_job(
      "JobId=1 JobName=a.sh UserId=root(0) JobState=FAILED Reason=NonZeroExitCode Dependency=(null) ExitCode=3:0 "
      "RunTime=1-02:03:04 TimeLimit=UNLIMITED WorkDir=/tmp/my run StdErr=/tmp/my run/a.out\n",
      "/tmp/my run");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->state, "FAILED");
  EXPECT_EQ(s->exit_code, 3);
  EXPECT_EQ(s->signal, 0);
  EXPECT_DOUBLE_EQ(s->run_time_s, ((24 + 2) * 60 + 3) * 60 + 4);
  EXPECT_TRUE(s->in_work_dir);
  EXPECT_FALSE(parse_scontrol_job("JobState=RUNNING WorkDir=/tmp/my run2 Power=", "/tmp/my run")->in_work_dir);
  EXPECT_FALSE(parse_scontrol_job("JobState=RUNNING WorkDir=/tmp/my run StdErr=x", "/tmp/my")->in_work_dir);
  EXPECT_TRUE(parse_scontrol_job("JobState=RUNNING WorkDir=/tmp/my\n", "/tmp/my")->in_work_dir);
  EXPECT_EQ(parse_scontrol_job("slurm_load_jobs error: Invalid job id specified\n", "/w"), std::nullopt);
  // sacct -P: "CANCELLED by 0" carries the user; ExitCode 0:15 the signal.
  const auto a = parse_sacct_job("CANCELLED by 0|0:15|/w\n", "/w");
  ASSERT_TRUE(a);
  EXPECT_EQ(a->state, "CANCELLED");
  EXPECT_EQ(a->signal, 15);
  EXPECT_TRUE(a->in_work_dir);
  EXPECT_EQ(parse_sacct_job("Slurm accounting storage is disabled\n", "/w"), std::nullopt);
}

// ---- [executor] in a job file ----

namespace {

// good_job.toml with an [executor] table whose fields start on line 5.
fs::path job_with_executor(const std::string& name, const std::string& fields) {
  std::string text = read_text_file(kData + "/config/good_job.toml");
  text = std::regex_replace(text, std::regex("material = \"good_material.toml\"\n"), "");
  text = std::regex_replace(text, std::regex("\"../instron/basic.csv\""), "\"" + kData + "/instron/basic.csv\"");
  text = std::regex_replace(text, std::regex("name = \"config-test\"\n"), "");
  const fs::path path = fresh_dir("config") / (name + ".toml");
  std::ofstream(path) << "name = \"config-test\"\nmaterial = \"" << kData << "/config/good_material.toml\"\n\n[executor]\n"
                      << fields << "\n" << text;
  return path;
}

std::string executor_error(const std::string& fields) {
  const fs::path path = job_with_executor("bad", fields);
  try {
    load_job_file(path);
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    return message.rfind(path.string(), 0) == 0 ? message.substr(path.string().size()) : message;
  }
  return "no error";
}

}  // namespace

TEST(SlurmConfig, ExecutorTableIsRead) {
  const CalibrationJob job = load_job_file(job_with_executor(
      "good", "kind = \"slurm\"\npartition = \"batch\"\naccount = \"lab-7\"\ntime_limit_s = \"2 h\"\nmax_queued = 16\n"
              "cpus_per_task = 2\nextra_args = [\"--qos=short\"]"));
  EXPECT_EQ(job.executor.kind, ExecutorSettings::Kind::slurm);
  EXPECT_EQ(job.executor.slurm.partition, "batch");
  EXPECT_EQ(job.executor.slurm.account, "lab-7");
  EXPECT_DOUBLE_EQ(job.executor.slurm.time_limit_s, 7200);
  EXPECT_EQ(job.executor.slurm.tasks_per_run, 1);  // mpi_ranks
  EXPECT_EQ(job.executor.slurm.cpus_per_task, 2);
  EXPECT_EQ(job.executor.slurm.extra_args, std::vector<std::string>{"--qos=short"});
  EXPECT_EQ(simulations_at_once(job), 16);
  CalibrationJob local = load_job_file(kData + "/config/good_job.toml");
  EXPECT_EQ(local.executor.kind, ExecutorSettings::Kind::local);
  EXPECT_EQ(simulations_at_once(local), 2);  // parallel_runs
  EXPECT_EQ(local.executor.retries, 1);
  EXPECT_EQ(load_job_file(job_with_executor("retries", "retries = 0")).executor.retries, 0);  // under kind 'local' too
  set_executor_kind(local, "slurm");       // calib --executor slurm
  EXPECT_EQ(local.executor.kind, ExecutorSettings::Kind::slurm);
  EXPECT_EQ(simulations_at_once(local), 2);  // no max_queued: parallel_runs
  EXPECT_THROW(set_executor_kind(local, "pbs"), ConfigError);
}

TEST(SlurmConfig, BadExecutorFieldsNameFileLineAndField) {
  EXPECT_EQ(executor_error("kind = \"pbs\""), ":5: field 'executor.kind': 'pbs' is not 'local' or 'slurm'");
  EXPECT_EQ(executor_error("kind = \"slurm\"\npartition = \"gpu; rm -rf ~\""),
            ":6: field 'executor.partition': 'gpu; rm -rf ~' is not a Slurm name (1 to 64 of A-Z a-z 0-9 _ . -, "
            "starting with a letter or digit)");
  EXPECT_EQ(executor_error("kind = \"slurm\"\naccount = \"\""),
            ":6: field 'executor.account': '' is not a Slurm name (1 to 64 of A-Z a-z 0-9 _ . -, starting with a letter "
            "or digit)");
  EXPECT_EQ(executor_error("kind = \"slurm\"\ntime_limit_s = \"2 days\""),
            ":6: field 'executor.time_limit_s': unknown unit 'days' in \"2 days\" (units of s: s, sec, ms, min, h)");
  EXPECT_EQ(executor_error("kind = \"slurm\"\nextra_args = [\"--wrap=id\"]"),
            ":6: field 'executor.extra_args': '--wrap=id' is not an sbatch option graincal passes on (--qos=NAME, "
            "--constraint=NAME, --reservation=NAME, --mem-per-cpu=N[K|M|G], --mem=N[K|M|G], --exclusive, --nice=N)");
  EXPECT_EQ(executor_error("kind = \"slurm\"\nmax_queued = 0"), ":6: field 'executor.max_queued': must be in [1, 10000], got 0");
  EXPECT_EQ(executor_error("retries = 11"), ":5: field 'executor.retries': must be in [0, 10], got 11");
  EXPECT_EQ(executor_error("kind = \"local\"\npartition = \"batch\""),
            ":6: field 'executor.partition': does not apply to kind 'local'");
  EXPECT_EQ(executor_error("kind = \"slurm\"\nqueue = \"batch\""), ":6: field 'executor.queue': unknown field");
}

TEST(SlurmConfig, TasksPerRunCoverTheMpiRanks) {
  const fs::path path = job_with_executor("ranks", "kind = \"slurm\"\ntasks_per_run = 2");
  std::string text = read_text_file(path);
  text.insert(0, "mpi_ranks = 4\n");
  std::ofstream(path) << text;
  try {
    load_job_file(path);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.what(), path.string() + ":7: field 'executor.tasks_per_run': must be >= mpi_ranks (4): each run's "
                                         "mpirun needs a task per rank");
  }
}

// ---- Against a local Slurm ----

TEST(Slurm, RunsAProgramAsABatchJobAndReportsItsExitCode) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("exit");
  const int before = slurm_submissions();
  const ProcessOutcome o = run_slurm(shell_spec(dir, "echo \"on $SLURM_JOB_NODELIST\"; exit 3"), {});
  EXPECT_EQ(o.exit_code, 3);
  EXPECT_FALSE(o.timed_out);
  EXPECT_FALSE(o.failed_to_start);
  EXPECT_EQ(read_text_file(dir / "screen.txt"), "on localhost\n");
  EXPECT_EQ(slurm_submissions(), before + 1);
  EXPECT_TRUE(fs::exists(dir / kSlurmJobIdFile));
  EXPECT_EQ(slurm_jobs_in_flight(), 0u);
}

TEST(Slurm, SbatchRefusingTheJobIsAFailureToStartWithItsMessage) {
  REQUIRE_SLURM();
  SlurmOptions o;
  o.partition = "nosuch";
  const ProcessOutcome out = run_slurm(shell_spec(fresh_dir("refused"), "true"), o);
  EXPECT_TRUE(out.failed_to_start);
  EXPECT_EQ(out.message.rfind("sbatch failed (exit code 1): ", 0), 0u) << out.message;
  EXPECT_NE(out.message.find("invalid partition specified: nosuch"), std::string::npos) << out.message;
  // Through the engine and the cache: a failed point with sbatch's words, not remembered (a
  // rerun with the partition fixed submits it).
  ExecutorSettings e = slurm_executor();
  e.slurm = o;
  const fs::path dir = fresh_dir("refused-engine");
  const liggghts::LiggghtsEngine engine({"liggghts", 1, dir / "packings", e, nullptr});
  Evaluator evaluator(engine, dir / "cache", 1);
  const auto r = evaluator.run_all({load_scenario_file(kData + "/ci_scale/scenario.toml")}).front();
  ASSERT_FALSE(r.result);
  EXPECT_EQ(r.result.error().kind, Failure::Kind::not_run);
  EXPECT_EQ(r.result.error().message.rfind("could not submit LIGGGHTS: sbatch failed (exit code 1): ", 0), 0u)
      << r.result.error().message;
  EXPECT_FALSE(fs::exists(evaluator.folder_of(r.key) / "failure.json"));
}

TEST(Slurm, AFailingLiggghtsIsClassifiedAsItIsLocally) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("lost");
  const Scenario s = load_scenario_file(kData + "/ci_scale/scenario.toml");
  const liggghts::LiggghtsEngine engine({kData + "/fake_liggghts/lost_atoms.sh", 1, dir / "packings", slurm_executor(), nullptr});
  const auto r = engine.run(s, dir / "run", {});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Failure::Kind::lost_atoms);
  EXPECT_EQ(r.error().message.substr(0, 63), "ERROR: Lost atoms: original 98 current 97 (../thermo.cpp:398) (");
}

TEST(Slurm, AHungLiggghtsIsScancelledAtItsLimit) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("hang");
  Scenario s = load_scenario_file(kData + "/ci_scale/scenario.toml");
  s.numerics.wall_time_limit_s = 3;
  const liggghts::LiggghtsEngine engine({kData + "/fake_liggghts/hang.sh", 1, dir / "packings", slurm_executor(), nullptr});
  const auto start = std::chrono::steady_clock::now();
  const auto r = engine.run(s, dir / "run", {});
  const double wall = seconds_since(start);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Failure::Kind::timeout);
  EXPECT_LT(wall, 20.0);  // 3 s of running, the queue and the polls; hang.sh itself sleeps 60 s
  // The fill hung; its job is gone from the node.
  fs::path fill;
  for (const auto& entry : fs::directory_iterator(dir / "packings")) fill = entry.path();
  ASSERT_FALSE(recorded_id(fill).empty());
  EXPECT_EQ(state_within_10_s(recorded_id(fill), "CANCELLED"), "CANCELLED");
  std::cout << "[ measured ] hung run scancelled after " << wall << " s (limit 3 s)\n";
}

TEST(Slurm, CancelScancelsTheJob) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("cancel");
  std::atomic<bool> cancel{false};
  ProcessOutcome o;
  std::thread waiter([&] { o = run_slurm(shell_spec(dir, "sleep 60"), {}, {}, &cancel); });
  while (!fs::exists(dir / kSlurmJobIdFile)) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std::this_thread::sleep_for(std::chrono::seconds(2));
  cancel = true;
  waiter.join();
  EXPECT_TRUE(o.cancelled);
  EXPECT_FALSE(o.timed_out);
  EXPECT_LT(o.wall_time_s, 10.0);
  EXPECT_EQ(state_within_10_s(recorded_id(dir), "CANCELLED"), "CANCELLED");
}

// Someone's scancel is no failure of the run: cancelled, with the reason, and the engine's
// failure is not_run (a rerun submits it again).
TEST(Slurm, AJobCancelledByHandIsCutShortNotFailed) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("by-hand");
  ProcessOutcome o;
  std::thread waiter([&] { o = run_slurm(shell_spec(dir, "sleep 60"), {}); });
  while (recorded_id(dir).empty()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::string id = recorded_id(dir);
  ASSERT_EQ(state_within_10_s(id, "RUNNING"), "RUNNING");
  std::system(("scancel " + id).c_str());
  waiter.join();
  EXPECT_TRUE(o.cancelled);
  EXPECT_FALSE(o.timed_out);
  EXPECT_EQ(o.message, "Slurm job " + id + " ended CANCELLED (not by graincal)");
  // Its script may have recorded the killed command's 143 (it races Slurm's kill: seen in some
  // runs); once Slurm forgets the job (simulated: an id it never gave), that signalled code
  // does not pass for a finished run.
  std::ofstream(dir / kSlurmExitCodeFile) << "143\n";
  std::ofstream(dir / kSlurmJobIdFile) << "999999\n";
  EXPECT_FALSE(make_launcher(slurm_executor())->holds_earlier_run(dir, dir / "screen.txt"));
  std::ofstream(dir / kSlurmExitCodeFile) << "0\n";  // a normal end is used as it is
  EXPECT_TRUE(make_launcher(slurm_executor())->holds_earlier_run(dir, dir / "screen.txt"));
}

TEST(Slurm, ARestartPicksUpTheJobStillRunningInsteadOfSubmittingAgain) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("restart");
  const ProcessSpec spec = shell_spec(dir, "sleep 4; echo finished; exit 0");
  // A session submits and is killed: the job runs on.
  const auto id = submit_slurm_job(spec, {});
  ASSERT_TRUE(id) << id.error();
  const int before = slurm_submissions();
  const auto launcher = make_launcher(slurm_executor());
  EXPECT_TRUE(launcher->holds_earlier_run(dir, spec.output_path));
  // The restarted session waits for it.
  const ProcessOutcome o = launcher->run(spec, {}, nullptr);
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_EQ(read_text_file(dir / "screen.txt"), "finished\n");
  EXPECT_EQ(slurm_submissions(), before);  // no second sbatch
  EXPECT_EQ(read_text_file(dir / kSlurmJobIdFile), *id + "\n");
  // Once more, after it completed with its output there: used as it is, again no sbatch.
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(launcher->run(spec, {}, nullptr).exit_code, 0);
  EXPECT_LT(seconds_since(start), 3.0);
  EXPECT_EQ(slurm_submissions(), before);
  // An id Slurm knows as another folder's job (ids that started again at 1) is no earlier run.
  const fs::path other = fresh_dir("restart-other");
  const auto others = submit_slurm_job(shell_spec(other, "sleep 30"), {});
  ASSERT_TRUE(others);
  std::ofstream(dir / kSlurmJobIdFile) << *others << "\n";
  EXPECT_FALSE(launcher->holds_earlier_run(dir, spec.output_path));
  std::system(("scancel " + *others).c_str());
  // A job that was cancelled is submitted anew.
  fs::remove(dir / kSlurmExitCodeFile);
  const auto cancelled = submit_slurm_job(shell_spec(dir, "sleep 60"), {});
  ASSERT_TRUE(cancelled);
  std::system(("scancel " + *cancelled).c_str());
  ASSERT_EQ(state_within_10_s(*cancelled, "CANCELLED"), "CANCELLED");
  EXPECT_FALSE(launcher->holds_earlier_run(dir, spec.output_path));
}

namespace {

// A small calibration job in dir (job.toml, truth.csv): the CI scenario on packing seed 1,
// friction free, one evaluation, so 1 fill + 3 compressions (the start and the
// identifiability Jacobian's two steps). The "measurement" is a native run (fast) at the
// sunflower values on packing seed 101.
void write_small_job(const fs::path& dir) {
  Scenario truth = load_scenario_file(kData + "/ci_scale/scenario.toml");
  truth.packing_seed = 101;
  const auto native = make_engine("native", 1, dir / "truth");
  const auto measured = Evaluator(*native, dir / "truth", 1).run_all({truth}).front();
  ASSERT_TRUE(measured.result) << measured.result.error().message;
  write_instron_csv(dir / "truth.csv", laboratory_curve(*measured.result, truth), {{"Synthetic", "yes"}});
  std::string scenario = read_text_file(kData + "/ci_scale/scenario.toml");
  scenario = std::regex_replace(scenario, std::regex("material = \"[^\"]*\""),
                                "material = \"" + std::string(GRAINCAL_SOURCE_DIR) + "/data/materials/sunflower.toml\"");
  scenario = std::regex_replace(scenario, std::regex("\\[numerics\\]\n"), "[numerics]\npacking_seeds = [1]\n");
  std::ofstream(dir / "job.toml") << "name = 'slurm-equality'\nparallel_runs = 2\n" << scenario
                                  << "\n[[test]]\nname = 'd40'\nmeasurement = 'truth.csv'\n"
                                  << "[[free]]\nname = 'static_friction'\nlower = 0.2\nupper = 0.9\nstart = 0.4\n"
                                  << "[optimizer]\nmax_evaluations = 1\n";
}

}  // namespace

// A small calibration through Slurm equals the local pool's: LIGGGHTS runs serially from the
// same decks on the same binary, so every number is bit for bit the same.
TEST(Slurm, CalibrationEqualsTheLocalPools) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("fit");
  ASSERT_NO_FATAL_FAILURE(write_small_job(dir));
  const auto fit = [&](const std::string& name, const ExecutorSettings& executor, int* sbatch_calls) {
    CalibrationJob job = load_job_file(dir / "job.toml");
    job.executor = executor;
    job.run_dir = dir / name;
    const auto engine = make_engine("liggghts", 1, job.run_dir, job.executor);
    std::ostringstream quiet;
    ProgressBoard board(quiet);
    Evaluator evaluator(*engine, job.run_dir, simulations_at_once(job), &board);
    const int before = slurm_submissions();
    const auto start = std::chrono::steady_clock::now();
    CalibrationResult r = calibrate(job, evaluator, board);
    std::cout << "[ measured ] " << name << ": " << r.simulations_run << " simulations, " << seconds_since(start)
              << " s wall\n";
    *sbatch_calls = slurm_submissions() - before;
    return r;
  };
  int local_sbatch = 0, slurm_sbatch = 0;
  const CalibrationResult local = fit("local", {}, &local_sbatch);
  const CalibrationResult slurm = fit("slurm", slurm_executor(), &slurm_sbatch);

  EXPECT_EQ(local_sbatch, 0);
  EXPECT_EQ(slurm_sbatch, slurm.simulations_run + 1);  // every compression and the fill
  ASSERT_FALSE(local.best.failed);
  ASSERT_FALSE(slurm.best.failed);
  ASSERT_EQ(local.history.size(), slurm.history.size());
  EXPECT_EQ(local.simulations_run, slurm.simulations_run);
  for (std::size_t k = 0; k < local.history.size(); ++k) {
    EXPECT_EQ(local.history[k].physical, slurm.history[k].physical);
    EXPECT_EQ(local.history[k].objective, slurm.history[k].objective) << "evaluation " << k;
    EXPECT_EQ(local.history[k].simulation_keys, slurm.history[k].simulation_keys);
    EXPECT_EQ(local.history[k].replicates[0][0].series.piston_force_n, slurm.history[k].replicates[0][0].series.piston_force_n);
  }
  ASSERT_EQ(local.parameters.size(), 1u);
  EXPECT_EQ(local.parameters[0].value, slurm.parameters[0].value);
  EXPECT_EQ(local.parameters[0].lower_95, slurm.parameters[0].lower_95);
  EXPECT_EQ(local.parameters[0].upper_95, slurm.parameters[0].upper_95);
  // Each Slurm run folder holds its job id; the local ones none.
  for (const auto& key : slurm.best.simulation_keys) {
    EXPECT_TRUE(fs::exists(dir / "slurm" / "sims" / key / kSlurmJobIdFile));
    EXPECT_FALSE(fs::exists(dir / "local" / "sims" / key / kSlurmJobIdFile));
  }
  std::cout << "[ measured ] nrmse local " << local.best.nrmse << " slurm " << slurm.best.nrmse << ", sbatch calls "
            << slurm_sbatch << "\n";
}

namespace {

// `calib fit <dir>/job.toml --executor slurm` in the background, its output in log.
pid_t start_calib_fit(const fs::path& dir, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(log.c_str(), "w", stderr) || !freopen(log.c_str(), "a", stdout)) _exit(126);
    execl(GRAINCAL_CALIB_EXE, "calib", "fit", (dir / "job.toml").c_str(), "--executor", "slurm", nullptr);
    _exit(127);
  }
  return pid;
}

// The Slurm job id of write_small_job's fill once it runs (within a minute), else the last seen.
std::string wait_for_running_fill(const fs::path& dir) {
  const fs::path packings = dir / "runs" / "slurm-equality" / "packings";
  std::string id;
  const auto start = std::chrono::steady_clock::now();
  while (seconds_since(start) < 60) {
    if (fs::exists(packings))
      for (const auto& entry : fs::directory_iterator(packings))
        if (const std::string found = recorded_id(entry.path()); !found.empty()) id = found;
    if (!id.empty() && job_state(id) == "RUNNING") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return id;
}

}  // namespace

// The user's Ctrl-C on `calib fit --executor slurm`: graincal scancels its own job and exits
// 130, and the cancelled run is not remembered as a failure (a restart runs it).
TEST(Slurm, CtrlCOnCalibFitScancelsItsJobs) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("interrupt");
  ASSERT_NO_FATAL_FAILURE(write_small_job(dir));
  const fs::path log = dir / "calib.txt";
  const pid_t pid = start_calib_fit(dir, log);
  ASSERT_GE(pid, 0);
  const std::string id = wait_for_running_fill(dir);
  ASSERT_EQ(job_state(id), "RUNNING") << read_text_file(log);
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << read_text_file(log);
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_NE(read_text_file(log).find("interrupted: cancelling 1 Slurm job(s) of this run"), std::string::npos)
      << read_text_file(log);
  EXPECT_EQ(state_within_10_s(id, "CANCELLED"), "CANCELLED");
  EXPECT_FALSE(fs::exists(dir / "runs" / "slurm-equality" / "sims")
                   ? std::any_of(fs::recursive_directory_iterator(dir / "runs" / "slurm-equality" / "sims"),
                                 fs::recursive_directory_iterator(),
                                 [](const auto& e) { return e.path().filename() == "failure.json"; })
                   : false);
}

// calib killed outright (SIGKILL: no handler runs) while its fill job runs: the job runs on,
// and the restarted calibration waits for it instead of submitting the fill again.
TEST(Slurm, ARestartedCalibrationWaitsForTheFillAKilledOneLeftRunning) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("killed");
  ASSERT_NO_FATAL_FAILURE(write_small_job(dir));
  const pid_t pid = start_calib_fit(dir, dir / "calib.txt");
  ASSERT_GE(pid, 0);
  const std::string id = wait_for_running_fill(dir);
  ASSERT_EQ(job_state(id), "RUNNING") << read_text_file(dir / "calib.txt");
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  EXPECT_EQ(job_state(id), "RUNNING");  // Slurm's job outlives graincal

  CalibrationJob job = load_job_file(dir / "job.toml");
  set_executor_kind(job, "slurm");
  const auto engine = make_engine("liggghts", 1, job.run_dir, job.executor);
  std::ostringstream quiet;
  ProgressBoard board(quiet);
  Evaluator evaluator(*engine, job.run_dir, simulations_at_once(job), &board);
  const int before = slurm_submissions();
  const CalibrationResult r = calibrate(job, evaluator, board);
  const int sbatch_calls = slurm_submissions() - before;
  ASSERT_FALSE(r.best.failed) << quiet.str();
  EXPECT_EQ(r.simulations_run, 3);
  EXPECT_EQ(sbatch_calls, 3);  // the compressions; the fill was the killed session's job
  EXPECT_EQ(state_within_10_s(id, "COMPLETED"), "COMPLETED");
  std::cout << "[ measured ] restart after SIGKILL: " << sbatch_calls << " sbatch calls for " << r.simulations_run
            << " compressions, fill job " << id << " was the killed session's\n";
}

// mpi_ranks 2 under Slurm: each job asks for 2 tasks and its script runs mpirun -np 2 in them.
TEST(Slurm, MpiRanksRunInsideTheJobsAllocation) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("mpi");
  const Scenario s = load_scenario_file(kData + "/ci_scale/scenario.toml");
  const liggghts::LiggghtsEngine engine({"liggghts", 2, dir / "packings", slurm_executor(), nullptr});
  const auto r = engine.run(s, dir / "run", {});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->particle_count, 60u);
  const std::string script = read_text_file(dir / "run" / kSlurmScript);
  EXPECT_NE(script.find("'mpirun' '-np' '2'"), std::string::npos) << script;
  const fs::path out = dir / "job.txt";
  std::system(("scontrol show job -o " + recorded_id(dir / "run") + " > " + out.string()).c_str());
  EXPECT_NE(read_text_file(out).find("NumTasks=2 "), std::string::npos) << read_text_file(out);
  // LIGGGHTS itself saw two ranks (whichever way the deck decomposes the domain).
  const std::string screen = read_text_file(dir / "run" / "screen.txt");
  EXPECT_NE(screen.find(" MPI processor grid"), std::string::npos) << screen;
  EXPECT_EQ(screen.find("1 by 1 by 1 MPI processor grid"), std::string::npos) << screen;
}

// A restart while the job still waits in the queue (held here) waits for it too, and the
// time in the queue does not count against the run's limit (5 s here, 6 s held). The limit
// leaves room for Slurm's own start and end on a busy machine: at 1 s a job that only echoes
// stayed RUNNING past it once in a CI run (Slurm's run time has a 1 s resolution).
TEST(Slurm, ARestartWaitsForAQueuedJobAndItsQueueTimeIsNotItsRunTime) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("queued");
  const ProcessSpec spec = shell_spec(dir, "echo ran", /*limit_s=*/5);
  // As submit_slurm_job does, but held from the start (--hold is no option graincal passes on).
  std::ofstream(dir / kSlurmScript) << slurm_batch_script(spec);
  const fs::path out = dir / "sbatch.txt";
  ASSERT_EQ(std::system(("sbatch --parsable --hold --chdir=" + dir.string() + " --output=" + (dir / "screen.txt").string() +
                         " " + (dir / kSlurmScript).string() + " > " + out.string())
                            .c_str()),
            0);
  const std::string id = read_text_file(out).substr(0, read_text_file(out).find('\n'));
  std::ofstream(dir / kSlurmJobIdFile) << id << "\n";
  ASSERT_EQ(job_state(id), "PENDING");
  const int before = slurm_submissions();
  std::thread release([&] {
    std::this_thread::sleep_for(std::chrono::seconds(6));
    std::system(("scontrol release " + id).c_str());
  });
  const ProcessOutcome o = make_launcher(slurm_executor())->run(spec, {}, nullptr);
  release.join();
  EXPECT_FALSE(o.timed_out);
  EXPECT_EQ(o.exit_code, 0);
  EXPECT_GT(o.wall_time_s, 6.0);
  EXPECT_EQ(read_text_file(dir / "screen.txt"), "ran\n");
  EXPECT_EQ(slurm_submissions(), before);
}

// A restart picking up a running job counts its limit from the job's start, not its own.
TEST(Slurm, ARestartCountsTheLimitFromTheJobsStart) {
  REQUIRE_SLURM();
  const fs::path dir = fresh_dir("limit");
  const ProcessSpec spec = shell_spec(dir, "sleep 60", /*limit_s=*/2);
  const auto id = submit_slurm_job(spec, {});
  ASSERT_TRUE(id) << id.error();
  ASSERT_EQ(state_within_10_s(*id, "RUNNING"), "RUNNING");
  std::this_thread::sleep_for(std::chrono::seconds(4));  // the killed session's job ran 4 s
  const ProcessOutcome o = run_slurm(spec, {});
  EXPECT_TRUE(o.timed_out);
  EXPECT_LT(o.wall_time_s, 1.0);  // over its limit at the first poll
  EXPECT_EQ(state_within_10_s(*id, "CANCELLED"), "CANCELLED");
}
