#include "numerics/least_squares.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace graincal {
namespace {

// The final estimate: a Gauss-Newton step on a linear model r(x) = r0 + J (x - xb) fitted by
// least squares to every evaluation near the best point. Any single run carries the
// contact-network noise; the regression averages it over all nearby runs.
template <class Run>
void polish(OptimizationResult& result, const std::vector<std::pair<std::vector<double>, std::vector<double>>>& seen,
            const Run& run, const LeastSquaresSettings& settings) {
  if (!settings.polish || result.best_unit_x.empty()) return;
  const std::vector<double> xb = result.best_unit_x;
  const std::size_t k = xb.size();
  // Near: within the finest difference steps, where a linear model of the residuals holds;
  // the first, coarse steps (a factor 1.3 in G on a log range) would bend it (the curve goes
  // as G^(-2/3)) and did bias G by 4 % at CI scale.
  const double radius = 3 * settings.min_difference_step;
  const auto near = [&] {
    std::vector<const std::pair<std::vector<double>, std::vector<double>>*> out;
    for (const auto& e : seen) {
      double d = 0;
      for (std::size_t p = 0; p < k; ++p) d = std::max(d, std::abs(e.first[p] - xb[p]));
      if (d <= radius && e.second.size() == seen.front().second.size()) out.push_back(&e);
    }
    return out;
  };
  auto points = near();
  // Too few neighbours for a regression: add a star of points around the best.
  const int budget = settings.max_evaluations - static_cast<int>(result.history.size());
  if (points.size() < 2 * k + 2 && budget >= static_cast<int>(2 * k) + 1) {
    std::vector<std::vector<double>> star;
    for (std::size_t p = 0; p < k; ++p)
      for (double sign : {1.0, -1.0}) {
        auto y = xb;
        y[p] = std::clamp(y[p] + sign * 2 * settings.min_difference_step, 0.0, 1.0);
        star.push_back(y);
      }
    run(star);
    points = near();
  }
  if (points.size() < k + 2 || settings.max_evaluations - static_cast<int>(result.history.size()) < 1) return;
  std::vector<std::pair<std::vector<double>, std::vector<double>>> runs;
  for (const auto* e : points) runs.push_back(*e);
  const LinearResidualModel model = fit_linear_residual_model(runs, xb);
  const Eigen::VectorXd& r0 = model.r0;
  const Eigen::MatrixXd& J = model.J;
  const Eigen::VectorXd delta = (J.transpose() * J).ldlt().solve(-J.transpose() * r0);
  auto x = xb;
  for (std::size_t p = 0; p < k; ++p)
    x[p] = std::clamp(x[p] + std::clamp(delta(static_cast<Eigen::Index>(p)), -radius, radius), 0.0, 1.0);
  const auto out = run({x});
  if (out.front().empty()) return;
  // The regression's minimiser is the estimate, even where one noisy run elsewhere scored lower.
  result.best_unit_x = x;
  result.best_objective = sum_of_squares(out.front());
  result.polished = true;
}

}  // namespace

LinearResidualModel fit_linear_residual_model(const std::vector<std::pair<std::vector<double>, std::vector<double>>>& runs,
                                              const std::vector<double>& centre) {
  const auto m = static_cast<Eigen::Index>(runs.size());
  const auto k = static_cast<Eigen::Index>(centre.size());
  const auto n = static_cast<Eigen::Index>(runs.front().second.size());
  Eigen::MatrixXd design(m, k + 1);
  Eigen::MatrixXd targets(m, n);
  for (Eigen::Index i = 0; i < m; ++i) {
    const auto& [x, r] = runs[static_cast<std::size_t>(i)];
    design(i, 0) = 1;
    for (Eigen::Index p = 0; p < k; ++p) design(i, p + 1) = x[static_cast<std::size_t>(p)] - centre[static_cast<std::size_t>(p)];
    for (Eigen::Index j = 0; j < n; ++j) targets(i, j) = r[static_cast<std::size_t>(j)];
  }
  const Eigen::MatrixXd coef = design.colPivHouseholderQr().solve(targets);  // (k+1) x n
  return {coef.row(0).transpose(), coef.bottomRows(k).transpose()};
}

OptimizationResult minimize_least_squares(const BatchResiduals& residuals, const std::vector<double>& start_unit_x,
                                          const LeastSquaresSettings& settings) {
  OptimizationResult result;
  const std::size_t k = start_unit_x.size();
  std::vector<std::pair<std::vector<double>, std::vector<double>>> seen;  // (x, residuals) of good points
  const auto run = [&](const std::vector<std::vector<double>>& points) {
    auto out = residuals(points);
    for (std::size_t p = 0; p < points.size(); ++p) {
      if (!out[p].empty()) seen.emplace_back(points[p], out[p]);
      const double f = out[p].empty() ? INFINITY : sum_of_squares(out[p]);
      result.history.push_back({points[p], f});
      if (f < result.best_objective || result.history.size() == 1) {
        result.best_objective = f;
        result.best_unit_x = points[p];
      }
    }
    return out;
  };
  // The polish's regression point is kept out of the iterations' budget: without it a fit
  // that spends every evaluation ends on its noisiest estimate, the single best run.
  const int polish_reserve = settings.polish ? 1 : 0;
  const auto budget_left = [&] {
    return settings.max_evaluations - polish_reserve - static_cast<int>(result.history.size());
  };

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
  polish(result, seen, run, settings);
  result.evaluations = static_cast<int>(result.history.size());
  return result;
}

}  // namespace graincal
