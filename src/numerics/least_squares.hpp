#pragma once
// A Levenberg-Marquardt fit of a residual vector over the unit box, built for noisy,
// expensive simulations: finite-difference Jacobians with steps well above the noise, taken
// in parallel batches, and two trial steps (two damping values) per iteration, also batched.
//
// The default fit: DEM curves carry ~1-2 % chaotic noise, which BOBYQA's interpolation models
// fit once its trust region shrinks; least squares on the whole residual vector with large
// difference steps averages it out (docs/decisions/0003-least-squares-and-the-cache-on-dem-noise.md).
#include <functional>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "numerics/optimizer.hpp"

namespace graincal {

// Residual vectors for a batch of unit-box points; an empty vector marks a failed point.
using BatchResiduals = std::function<std::vector<std::vector<double>>(const std::vector<std::vector<double>>& unit_points)>;

struct LeastSquaresSettings {
  int max_evaluations = 40;
  double initial_difference_step = 0.08;  // unit box; shrinks towards min_difference_step
  double min_difference_step = 0.02;
  double step_tolerance = 0.005;          // stop when accepted steps are shorter (unit box, max norm)
  double initial_damping = 1e-3;
  bool polish = true;  // finish with a regression Gauss-Newton step over nearby runs
};

// The objective both residual searches minimise.
inline double sum_of_squares(const std::vector<double>& residuals) {
  double s = 0;
  for (double v : residuals) s += v * v;
  return s;
}

// A linear model of the residual vector, r(x) = r0 + J (x - centre), fitted by least squares
// to runs (unit-box point, residuals): the regression both searches average DEM noise with.
struct LinearResidualModel {
  Eigen::VectorXd r0;  // at the centre
  Eigen::MatrixXd J;   // residuals x parameters
};
LinearResidualModel fit_linear_residual_model(const std::vector<std::pair<std::vector<double>, std::vector<double>>>& runs,
                                              const std::vector<double>& centre);

OptimizationResult minimize_least_squares(const BatchResiduals& residuals, const std::vector<double>& start_unit_x,
                                          const LeastSquaresSettings& settings);

}  // namespace graincal
