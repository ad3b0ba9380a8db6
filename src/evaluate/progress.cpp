#include "evaluate/progress.hpp"

#include <ostream>

#include <fmt/format.h>

namespace graincal {
namespace {
std::string clock(double s) {
  const long t = static_cast<long>(s);
  return t >= 3600 ? fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60) : fmt::format("{}m{:02}s", t / 60, t % 60);
}
const char* stage_name(int stage) {
  switch (stage) {
    case 0: return "fill";
    case 1: return "settle";
    case 2: return "preload";
    case 3: return "loading";
    case 4: return "unloading";
  }
  return "?";
}
}  // namespace

ProgressBoard::ProgressBoard(std::ostream& out, double live_interval_s)
    : out_(out), start_(std::chrono::steady_clock::now()), live_interval_s_(live_interval_s) {}

double ProgressBoard::elapsed_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressBoard::set_plan(int planned_evaluations) {
  std::lock_guard guard(mutex_);
  planned_ = planned_evaluations;
}

void ProgressBoard::simulation_progress(const std::string& key, const Progress& p) {
  std::lock_guard guard(mutex_);
  running_[key] = p;
  const double now = elapsed_s();
  if (now - last_live_s_ < live_interval_s_) return;
  last_live_s_ = now;
  std::string line = fmt::format("[{}] running:", clock(now));
  for (const auto& [k, q] : running_) {
    line += fmt::format(" {}:{} t={:.3f}s", k.substr(0, 6), q.phase == "fill" ? "fill" : stage_name(q.stage), q.simulated_time_s);
    if (q.phase != "fill") line += fmt::format(" F={:.0f}N", q.piston_force_n);
    if (q.fraction_done > 0.05 && q.wall_time_s > 2)
      line += fmt::format(" ~{} left", clock(q.wall_time_s * (1 - q.fraction_done) / q.fraction_done));
  }
  out_ << line << "\n" << std::flush;
}

void ProgressBoard::simulation_done(const std::string& key, const std::string& summary) {
  std::lock_guard guard(mutex_);
  running_.erase(key);
  out_ << fmt::format("[{}] simulation {} {}\n", clock(elapsed_s()), key.substr(0, 12), summary) << std::flush;
}

void ProgressBoard::evaluation_done(int index, double objective, const std::string& parameters, bool is_best) {
  std::lock_guard guard(mutex_);
  ++done_;
  if (is_best || done_ == 1) {
    best_ = objective;
    best_parameters_ = parameters;
  }
  const double now = elapsed_s();
  std::string left;
  if (planned_ > 0 && done_ < planned_)
    left = fmt::format(", at most ~{} left", clock(now / done_ * (planned_ - done_)));
  out_ << fmt::format("[{}] evaluation {}{}: nrmse {:.4g} at {} | best {:.4g} at {}{}\n", clock(now), index,
                      planned_ > 0 ? fmt::format("/{}", planned_) : "", objective, parameters, best_, best_parameters_, left)
       << std::flush;
}

void ProgressBoard::batch_progress(std::size_t done, std::size_t total, double batch_elapsed_s) {
  std::lock_guard guard(mutex_);
  std::string left;
  if (done > 0 && done < total)
    left = fmt::format(", ~{} left", clock(batch_elapsed_s / static_cast<double>(done) * static_cast<double>(total - done)));
  out_ << fmt::format("[{}] batch: {} of {} simulations done{}\n", clock(elapsed_s()), done, total, left) << std::flush;
}

void ProgressBoard::message(const std::string& text) {
  std::lock_guard guard(mutex_);
  out_ << fmt::format("[{}] {}\n", clock(elapsed_s()), text) << std::flush;
}

}  // namespace graincal
