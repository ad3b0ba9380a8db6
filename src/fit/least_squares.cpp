#include "fit/least_squares.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace graincal {
namespace {

double sum_of_squares(const std::vector<double>& r) {
  double s = 0;
  for (double v : r) s += v * v;
  return s;
}

}  // namespace

OptimizationResult minimize_least_squares(const BatchResiduals& residuals, const std::vector<double>& start_unit_x,
                                          const LeastSquaresSettings& settings) {
  OptimizationResult result;
  const std::size_t k = start_unit_x.size();
  const auto run = [&](const std::vector<std::vector<double>>& points) {
    auto out = residuals(points);
    for (std::size_t p = 0; p < points.size(); ++p) {
      const double f = out[p].empty() ? INFINITY : sum_of_squares(out[p]);
      result.history.push_back({points[p], f});
      if (f < result.best_objective || result.history.size() == 1) {
        result.best_objective = f;
        result.best_unit_x = points[p];
      }
    }
    return out;
  };
  const auto budget_left = [&] { return settings.max_evaluations - static_cast<int>(result.history.size()); };

  std::vector<double> x = start_unit_x;
  for (auto& v : x) v = std::clamp(v, 0.0, 1.0);
  std::vector<double> r = run({x}).front();
  if (r.empty()) {
    result.stop_reason = "the start point failed";
    result.evaluations = static_cast<int>(result.history.size());
    return result;
  }
  double f = sum_of_squares(r);
  double h = settings.initial_difference_step;
  double damping = settings.initial_damping;
  result.stop_reason = "maximum evaluations reached";
  while (budget_left() >= static_cast<int>(k) + 1) {
    // Forward differences, stepping inwards at a face of the box.
    std::vector<std::vector<double>> points;
    std::vector<double> steps(k);
    for (std::size_t p = 0; p < k; ++p) {
      auto y = x;
      steps[p] = y[p] + h <= 1.0 ? h : -h;
      y[p] += steps[p];
      points.push_back(y);
    }
    const auto rj = run(points);
    const auto n = static_cast<Eigen::Index>(r.size());
    Eigen::MatrixXd J(n, static_cast<Eigen::Index>(k));
    bool ok = true;
    for (std::size_t p = 0; p < k; ++p) {
      if (rj[p].size() != r.size()) {
        ok = false;
        break;
      }
      for (Eigen::Index i = 0; i < n; ++i) J(i, static_cast<Eigen::Index>(p)) = (rj[p][i] - r[i]) / steps[p];
    }
    if (!ok) {
      result.stop_reason = "a Jacobian run failed";
      break;
    }
    Eigen::VectorXd rv = Eigen::Map<const Eigen::VectorXd>(r.data(), n);
    const Eigen::MatrixXd JtJ = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * rv;
    // Two damping values tried at once (one batch): the usual and a more cautious one.
    const auto trial = [&](double lambda) {
      Eigen::MatrixXd A = JtJ;
      A.diagonal() += lambda * JtJ.diagonal().cwiseMax(1e-12);
      const Eigen::VectorXd delta = A.ldlt().solve(-g);
      auto y = x;
      for (std::size_t p = 0; p < k; ++p) y[p] = std::clamp(y[p] + delta(static_cast<Eigen::Index>(p)), 0.0, 1.0);
      return y;
    };
    if (budget_left() < 1) break;
    std::vector<std::vector<double>> trials{trial(damping)};
    if (budget_left() >= 2) trials.push_back(trial(damping * 10));
    const auto rt = run(trials);
    int accepted = -1;
    double f_best = f;
    for (std::size_t t = 0; t < trials.size(); ++t)
      if (!rt[t].empty() && sum_of_squares(rt[t]) < f_best) {
        f_best = sum_of_squares(rt[t]);
        accepted = static_cast<int>(t);
      }
    if (accepted >= 0) {
      double step = 0;
      for (std::size_t p = 0; p < k; ++p) step = std::max(step, std::abs(trials[accepted][p] - x[p]));
      x = trials[accepted];
      r = rt[accepted];
      f = f_best;
      damping = accepted == 0 ? std::max(damping / 3, 1e-7) : damping * 3;
      // Difference steps follow the step length, but stay above the noise.
      h = std::clamp(2 * step, settings.min_difference_step, settings.initial_difference_step);
      if (step < settings.step_tolerance) {
        result.stop_reason = "step below tolerance";
        break;
      }
    } else {
      damping *= 30;
      if (h <= settings.min_difference_step && damping > 1e3) {
        result.stop_reason = "no further decrease within the noise";
        break;
      }
      h = std::max(settings.min_difference_step, h / 2);
    }
  }
  result.evaluations = static_cast<int>(result.history.size());
  return result;
}

}  // namespace graincal
