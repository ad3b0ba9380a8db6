#include "numerics/regression_search.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "numerics/sobol_sequence.hpp"

namespace graincal {
namespace {

using Point = std::vector<double>;

double max_distance(const Point& a, const Point& b) {
  double d = 0;
  for (std::size_t p = 0; p < a.size(); ++p) d = std::max(d, std::abs(a[p] - b[p]));
  return d;
}

// The minimiser of |r0 + J d|^2 over lower <= d <= upper: solve for the free coordinates,
// pin those that leave their bounds, repeat (an active set; at most k passes). A tiny ridge
// keeps a direction the data do not see from running to the box's face.
Eigen::VectorXd constrained_step(const LinearResidualModel& model, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  const Eigen::Index k = model.J.cols();
  Eigen::VectorXd d = Eigen::VectorXd::Zero(k);
  std::vector<bool> pinned(static_cast<std::size_t>(k), false);
  for (Eigen::Index pass = 0; pass <= k; ++pass) {
    std::vector<Eigen::Index> free;
    for (Eigen::Index p = 0; p < k; ++p)
      if (!pinned[static_cast<std::size_t>(p)]) free.push_back(p);
    if (free.empty()) break;
    Eigen::VectorXd rhs = model.r0;
    for (Eigen::Index p = 0; p < k; ++p)
      if (pinned[static_cast<std::size_t>(p)]) rhs += model.J.col(p) * d(p);
    Eigen::MatrixXd Jf(model.J.rows(), static_cast<Eigen::Index>(free.size()));
    for (std::size_t f = 0; f < free.size(); ++f) Jf.col(static_cast<Eigen::Index>(f)) = model.J.col(free[f]);
    Eigen::MatrixXd A = Jf.transpose() * Jf;
    A.diagonal() += 1e-9 * A.diagonal().cwiseMax(1e-12);
    const Eigen::VectorXd df = A.ldlt().solve(-Jf.transpose() * rhs);
    bool moved = false;
    for (std::size_t f = 0; f < free.size(); ++f) {
      const Eigen::Index p = free[f];
      d(p) = df(static_cast<Eigen::Index>(f));
      if (d(p) < lower(p) || d(p) > upper(p)) {
        d(p) = std::clamp(d(p), lower(p), upper(p));
        pinned[static_cast<std::size_t>(p)] = true;
        moved = true;
      }
    }
    if (!moved) break;
  }
  return d;
}

}  // namespace

OptimizationResult minimize_by_regression(const BatchResiduals& residuals, const std::vector<double>& start_unit_x,
                                          const RegressionSearchSettings& settings) {
  OptimizationResult result;
  const std::size_t k = start_unit_x.size();
  std::vector<std::pair<Point, std::vector<double>>> pool;  // good runs
  const auto run = [&](const std::vector<Point>& points) {
    auto out = residuals(points);
    for (std::size_t p = 0; p < points.size(); ++p) {
      const bool good = !out[p].empty() && (pool.empty() || out[p].size() == pool.front().second.size());
      if (good) pool.emplace_back(points[p], out[p]);
      const double f = good ? sum_of_squares(out[p]) : INFINITY;
      result.history.push_back({points[p], f});
      if (f < result.best_objective || result.history.size() == 1) {
        result.best_objective = f;
        result.best_unit_x = points[p];
      }
    }
    return out;
  };
  const auto clamp_unit = [](Point x) {
    for (auto& v : x) v = std::clamp(v, 0.0, 1.0);
    return x;
  };
  const int per_round = settings.points_per_round > 0 ? settings.points_per_round : static_cast<int>(2 * k);
  // One evaluation is kept for the estimate itself.
  const auto budget_left = [&] { return settings.max_evaluations - 1 - static_cast<int>(result.history.size()); };

  Point centre = clamp_unit(start_unit_x);
  double w = settings.initial_half_width;
  std::vector<Point> batch{centre};
  for (std::size_t p = 0; p < k; ++p)
    for (double sign : {1.0, -1.0}) {
      Point y = centre;
      // At a face of the box the star point goes twice as far inwards instead.
      y[p] += sign * w;
      if (y[p] < 0 || y[p] > 1) y[p] = centre[p] - sign * 2 * w;
      batch.push_back(clamp_unit(y));
    }
  // Design offsets in [-1, 1]^k. The first two Sobol points are skipped: the origin (a corner)
  // and (0.5, ..., 0.5), which is the centre itself, already in each round's batch.
  const auto design = sobol_points(static_cast<std::size_t>(settings.max_evaluations) + 3, k, 0);
  std::size_t next_design = 2;
  result.stop_reason = "maximum evaluations reached";
  int short_steps = 0;
  Point estimate;
  while (true) {
    if (static_cast<int>(batch.size()) > budget_left()) batch.resize(static_cast<std::size_t>(std::max(0, budget_left())));
    if (batch.empty()) break;
    run(batch);
    std::vector<std::pair<Point, std::vector<double>>> inside;
    for (const auto& e : pool)
      if (max_distance(e.first, centre) <= w * (1 + 1e-9)) inside.push_back(e);
    if (inside.size() < k + 2) {
      // Too few good runs in the box for a model (runs failed): widen it to the nearest ones.
      std::vector<std::pair<Point, std::vector<double>>> sorted = pool;
      std::sort(sorted.begin(), sorted.end(), [&](const auto& a, const auto& b) {
        return max_distance(a.first, centre) < max_distance(b.first, centre);
      });
      if (sorted.size() < k + 2) {
        result.stop_reason = "too few successful runs for a model";
        break;
      }
      inside.assign(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k + 2));
    }
    const LinearResidualModel model = fit_linear_residual_model(inside, centre);
    Eigen::VectorXd lower(static_cast<Eigen::Index>(k)), upper(static_cast<Eigen::Index>(k));
    for (std::size_t p = 0; p < k; ++p) {
      lower(static_cast<Eigen::Index>(p)) = std::max(-w, -centre[p]);
      upper(static_cast<Eigen::Index>(p)) = std::min(w, 1 - centre[p]);
    }
    const Eigen::VectorXd d = constrained_step(model, lower, upper);
    double step = 0;
    for (std::size_t p = 0; p < k; ++p) {
      centre[p] += d(static_cast<Eigen::Index>(p));
      step = std::max(step, std::abs(d(static_cast<Eigen::Index>(p))));
    }
    centre = clamp_unit(centre);
    estimate = centre;
    const bool at_narrowest = w <= settings.min_half_width * (1 + 1e-9);
    short_steps = at_narrowest && step < settings.step_tolerance ? short_steps + 1 : 0;
    if (short_steps >= 2) {
      result.stop_reason = "step below tolerance";
      break;
    }
    // A step inside the inner half of the box: the valley is inside it, so look closer.
    if (step < 0.5 * w) w = std::max(settings.min_half_width, w * settings.shrink);
    batch = {centre};
    for (int i = 1; i < per_round && next_design < design.size(); ++i, ++next_design) {
      Point y = centre;
      for (std::size_t p = 0; p < k; ++p) y[p] += w * (2 * design[next_design][p] - 1);
      batch.push_back(clamp_unit(y));
    }
  }
  // A budget too small for the first batch (one evaluation): the start alone is the answer.
  if (result.history.empty()) run({centre});
  if (!estimate.empty()) {
    const auto out = run({estimate});
    if (!out.front().empty() && (pool.empty() || out.front().size() == pool.front().second.size())) {
      result.best_unit_x = estimate;
      result.best_objective = sum_of_squares(out.front());
      result.polished = true;
    }
  }
  result.evaluations = static_cast<int>(result.history.size());
  return result;
}

}  // namespace graincal
