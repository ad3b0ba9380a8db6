#include "evaluate/evaluator.hpp"

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/text_file.hpp"
#include "core/hash.hpp"
#include "core/run_folder.hpp"
#include "core/scenario_json.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

// A run killed by a signal or stopped at its time limit may have met a passing trouble (a node
// short of memory, a busy machine); what LIGGGHTS says of the deck (ERROR, lost atoms, NaN) will
// come again.
bool worth_retrying(Failure::Kind kind) { return kind == Failure::Kind::crashed || kind == Failure::Kind::timeout; }

Failure::Kind kind_from_string(const std::string& s) {
  for (auto k : {Failure::Kind::engine_error, Failure::Kind::lost_atoms, Failure::Kind::timeout, Failure::Kind::nan,
                 Failure::Kind::crashed, Failure::Kind::parse, Failure::Kind::io, Failure::Kind::not_run})
    if (to_string(k) == s) return k;
  return Failure::Kind::engine_error;
}

}  // namespace

Evaluator::Evaluator(const Engine& engine, fs::path run_dir, int parallel_runs, ProgressBoard* board, int retries)
    : engine_(engine), run_dir_(fs::absolute(run_dir)), parallel_runs_(std::max(1, parallel_runs)), board_(board),
      retries_(std::max(0, retries)) {
  fs::create_directories(run_dir_ / "sims");
}

std::string Evaluator::key_of(const Scenario& scenario) const { return hash_hex(engine_.fingerprint(scenario)); }

std::mutex& Evaluator::key_lock(const std::string& key) {
  std::lock_guard guard(key_locks_mutex_);
  return key_locks_[key];
}

void Evaluator::stop_if_unwritable(const fs::path& dir) const {
  if (auto problem = run_folder_problem(dir)) throw RunFolderError(run_folder_stop_message(run_dir_, *problem));
}

SimulationOutcome Evaluator::run_one(const Scenario& scenario) {
  SimulationOutcome outcome{key_of(scenario), fail(Failure::Kind::io, "not run"), false};
  const fs::path dir = folder_of(outcome.key);
  std::lock_guard guard(key_lock(outcome.key));
  if (fs::exists(dir / "result.json")) {
    try {
      outcome.result = simulation_result_from_json(nlohmann::json::parse(read_text_file(dir / "result.json")));
      outcome.from_cache = true;
      ++cache_hits_;
      return outcome;
    } catch (const std::exception&) {
      // A damaged cache entry is simply run again.
    }
  }
  if (fs::exists(dir / "failure.json")) {
    const auto j = nlohmann::json::parse(read_text_file(dir / "failure.json"), nullptr, false);
    if (!j.is_discarded()) {
      outcome.result = fail(kind_from_string(j.value("kind", "")), j.value("message", ""));
      outcome.from_cache = true;
      ++cache_hits_;
      return outcome;
    }
  }
  // A folder that cannot take a run's files stops the job before the run, not after it.
  stop_if_unwritable(dir);
  try {
    fs::create_directories(dir);
  } catch (const fs::filesystem_error& e) {
    throw RunFolderError(run_folder_stop_message(run_dir_, e.code().message() + " creating " + dir.string()));
  }
  const auto progress = [&](const Progress& p) {
    if (board_) board_->simulation_progress(outcome.key, p);
  };
  for (int attempt = 0;; ++attempt) {
    bool threw = false;
    try {
      outcome.result = engine_.run(scenario, dir, progress);
    } catch (const RunFolderError&) {
      throw;
    } catch (const std::exception& e) {
      // An engine must not take the calibration down: report the run as failed.
      outcome.result = fail(Failure::Kind::crashed, std::string("engine threw: ") + e.what());
      threw = true;  // graincal's own code: the same again on a second try
    }
    // A run that failed, or read its files, on a disk that filled or turned read-only meanwhile
    // tells nothing about its deck: stop rather than score (or cache) it.
    stop_if_unwritable(dir);
    if (outcome.result || threw || attempt >= retries_ || !worth_retrying(outcome.result.error().kind)) break;
    if (board_)
      board_->message(fmt::format("simulation {} failed ({}: {}); trying it again ({} of {})", outcome.key.substr(0, 12),
                                  to_string(outcome.result.error().kind), outcome.result.error().message,
                                  attempt + 1, retries_));
  }
  ++simulations_run_;
  if (outcome.result) {
    write_file_atomically(dir / "result.json", to_json(*outcome.result).dump());
    if (board_)
      board_->simulation_done(outcome.key, fmt::format("done: {} grains, {:.0f} s wall", outcome.result->particle_count,
                                                       outcome.result->wall_time_s));
  } else {
    // Deterministic failures are remembered; a time-out may pass on a quieter machine, and a
    // run that never ran (interrupted, refused by the scheduler) is tried again.
    if (outcome.result.error().kind != Failure::Kind::timeout && outcome.result.error().kind != Failure::Kind::not_run)
      write_file_atomically(dir / "failure.json", nlohmann::json{{"kind", to_string(outcome.result.error().kind)},
                                                                {"message", outcome.result.error().message}}
                                                      .dump());
    if (board_)
      board_->simulation_done(outcome.key, fmt::format("FAILED ({}): {}", to_string(outcome.result.error().kind),
                                                       outcome.result.error().message));
  }
  return outcome;
}

std::vector<SimulationOutcome> Evaluator::run_all(const std::vector<Scenario>& scenarios) {
  std::vector<SimulationOutcome> outcomes(scenarios.size(), SimulationOutcome{"", fail(Failure::Kind::io, "not run"), false});
  std::atomic<std::size_t> next{0}, finished{0};
  const auto start = std::chrono::steady_clock::now();
  // Batches of three or more (a noise probe's packings, a parallel prediction) say how far
  // they are after every simulation that ran.
  const bool report = board_ && scenarios.size() >= 3;
  // A worker's exception (a run folder that cannot take files) stops the others from starting
  // runs and is rethrown here once they have finished theirs.
  std::exception_ptr stop;
  std::mutex stop_mutex;
  const auto worker = [&] {
    for (std::size_t k = next++; k < scenarios.size(); k = next++) {
      try {
        outcomes[k] = run_one(scenarios[k]);
      } catch (...) {
        std::lock_guard guard(stop_mutex);
        if (!stop) stop = std::current_exception();
        next = scenarios.size();
        return;
      }
      const std::size_t done = ++finished;
      if (report && !outcomes[k].from_cache)
        board_->batch_progress(done, scenarios.size(),
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
  };
  const int threads = std::min<int>(parallel_runs_, static_cast<int>(scenarios.size()));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (stop) std::rethrow_exception(stop);
  return outcomes;
}

}  // namespace graincal
