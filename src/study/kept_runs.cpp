#include "study/kept_runs.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "core/error.hpp"
#include "core/text_file.hpp"

namespace graincal {

namespace fs = std::filesystem;

void run_kept(std::vector<KeptRun>& runs, int parallel_runs, const KeptRunHooks& hooks) {
  const auto accept = [&](std::size_t i, const nlohmann::json& result) {
    try {
      return hooks.accept(i, result);
    } catch (const std::exception&) {
      return false;
    }
  };
  std::mutex mutex;
  const auto finished = [&](std::size_t i) {
    std::lock_guard lock(mutex);
    if (hooks.finished) hooks.finished(i);
  };
  for (std::size_t i = 0; i < runs.size(); ++i) {
    KeptRun& run = runs[i];
    if (read_text_file(run.folder / "test.json") != run.key) continue;
    const std::string text = read_text_file(run.folder / "result.json");
    if (text.empty()) continue;
    nlohmann::json result;
    try {
      result = nlohmann::json::parse(text);
    } catch (const std::exception&) {
      continue;
    }
    run.reused = run.ok = accept(i, result);
    if (run.reused) finished(i);
  }
  std::atomic<std::size_t> next{0};
  const auto worker = [&] {
    for (std::size_t i = next++; i < runs.size(); i = next++) {
      KeptRun& run = runs[i];
      if (run.reused) continue;
      try {
        fs::create_directories(run.folder);
        const nlohmann::json result = hooks.simulate(i);
        write_text_file(run.folder / "result.json", result.dump() + "\n");
        write_text_file(run.folder / "test.json", run.key);
        run.ok = hooks.accept(i, result);
        if (!run.ok) run.error = "its result was not usable";
      } catch (const ConfigError&) {
        throw;
      } catch (const std::exception& e) {
        run.ok = false;
        run.error = e.what();
      }
      finished(i);
    }
  };
  std::vector<std::thread> threads;
  std::exception_ptr config_error;
  for (int k = 0; k < std::max(1, parallel_runs); ++k)
    threads.emplace_back([&] {
      try {
        worker();
      } catch (...) {
        std::lock_guard lock(mutex);
        config_error = std::current_exception();
        next = runs.size();
      }
    });
  for (std::thread& t : threads) t.join();
  if (config_error) std::rethrow_exception(config_error);
}

KeptRunTally::KeptRunTally(std::size_t runs, int parallel_runs)
    : start_(std::chrono::steady_clock::now()), to_simulate_(runs),
      parallel_(static_cast<std::size_t>(std::max(1, parallel_runs))) {}

void KeptRunTally::finished(const KeptRun& run) {
  ++done_;
  if (run.reused) --to_simulate_;
  else ++simulated_;
}

double KeptRunTally::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

double KeptRunTally::left_s() const {
  if (simulated_ == 0) return 0;
  const std::size_t pace = std::max(simulated_, std::min(parallel_, to_simulate_));
  return elapsed_s() * static_cast<double>(to_simulate_ - simulated_) / static_cast<double>(pace);
}

}  // namespace graincal
