// The evaluator's answers to failed runs and to a run folder that cannot take files, on the
// analytic stand-in engine (no LIGGGHTS; tests/unit/test_faults.cpp does the same on LIGGGHTS).
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "analytic_engine.hpp"
#include "common/small_oedometer.hpp"
#include "core/run_folder.hpp"
#include "core/text_file.hpp"
#include "evaluate/evaluator.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("graincal-test-evaluator-" + name);
  fs::remove_all(dir);
  return dir;
}

struct Attempts {
  SimulationOutcome outcome;
  int engine_runs;
  std::string log;
  bool failure_remembered;
};

Attempts run_once(const std::string& name, const std::function<std::optional<Failure>(int)>& failure_of_run,
             int retries = kDefaultRunRetries) {
  fakes::AnalyticEngine engine;
  engine.failure_of_run = failure_of_run;
  std::ostringstream log;
  ProgressBoard board(log);
  Evaluator evaluator(engine, fresh_dir(name), 1, &board, retries);
  const auto outcome = evaluator.run_all({test_scenarios::small_oedometer()}).front();
  return {outcome, engine.runs.load(), log.str(), fs::exists(evaluator.folder_of(outcome.key) / "failure.json")};
}

const Failure kCrash{Failure::Kind::crashed, "LIGGGHTS was killed by signal 9 in x"};

}  // namespace

TEST(EvaluatorFaults, ACrashedRunIsTriedOnceMoreAndItsSecondTryCounts) {
  const Attempts r = run_once("crash-once", [](int n) { return n == 1 ? std::optional(kCrash) : std::nullopt; });
  EXPECT_TRUE(r.outcome.result);
  EXPECT_EQ(r.engine_runs, 2);
  EXPECT_NE(r.log.find("] simulation " + r.outcome.key.substr(0, 12) +
                       " failed (crashed: LIGGGHTS was killed by signal 9 in x); trying it again (1 of 1)\n"),
            std::string::npos)
      << r.log;
}

TEST(EvaluatorFaults, ARunThatCrashesAgainCountsAsFailedAndIsRemembered) {
  const Attempts r = run_once("crash-twice", [](int) { return std::optional(kCrash); });
  ASSERT_FALSE(r.outcome.result);
  EXPECT_EQ(r.outcome.result.error().kind, Failure::Kind::crashed);
  EXPECT_EQ(r.engine_runs, 2);
  EXPECT_TRUE(r.failure_remembered);
}

TEST(EvaluatorFaults, ATimedOutRunIsTriedAgainButNotRemembered) {
  const Attempts r = run_once("timeout", [](int) { return std::optional(Failure{Failure::Kind::timeout, "slow"}); });
  EXPECT_EQ(r.engine_runs, 2);
  EXPECT_FALSE(r.failure_remembered);  // a quieter machine may finish it
}

TEST(EvaluatorFaults, WhatLiggghtsSaysOfADeckIsNotTriedAgain) {
  for (const auto kind : {Failure::Kind::lost_atoms, Failure::Kind::nan, Failure::Kind::engine_error, Failure::Kind::parse}) {
    const Attempts r = run_once("deterministic", [&](int) { return std::optional(Failure{kind, "said"}); });
    EXPECT_EQ(r.engine_runs, 1) << to_string(kind);
    EXPECT_TRUE(r.failure_remembered) << to_string(kind);
  }
}

TEST(EvaluatorFaults, NoRetriesRunsOnce) {
  const Attempts r = run_once("no-retries", [](int) { return std::optional(kCrash); }, 0);
  EXPECT_EQ(r.engine_runs, 1);
}

TEST(EvaluatorFaults, AWriteThatFailsNamesThePathAndTheReason) {
  const fs::path missing = fresh_dir("missing") / "sims";
  try {
    write_file_atomically(missing / "result.json", "{}");
    ADD_FAILURE() << "no error";
  } catch (const RunFolderError& e) {
    EXPECT_EQ(std::string(e.what()), "stopped: the run folder " + missing.string() + " cannot take more files: writing " +
                                         (missing / "result.json.tmp").string() +
                                         ": No such file or directory. Free space (or make it writable) and run the same "
                                         "command again: finished simulations are kept");
  }
  EXPECT_FALSE(run_folder_problem(missing));  // its parent exists and is writable
}
