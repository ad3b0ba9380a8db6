#include "numerics/optimize.hpp"

namespace graincal {

OptimizationResult optimize(const Objective& objective, const std::vector<double>& start_unit_x,
                            const OptimizerSettings& settings, LeastSquaresSettings least_squares) {
  if (settings.algorithm == "lm" && objective.residuals) {
    least_squares.max_evaluations = settings.max_evaluations;
    return minimize_least_squares(objective.residuals, start_unit_x, least_squares);
  }
  if (settings.algorithm == "regression" && objective.residuals) {
    RegressionSearchSettings regression;
    regression.max_evaluations = settings.max_evaluations;
    return minimize_by_regression(objective.residuals, start_unit_x, regression);
  }
  return minimize(objective.scalar, start_unit_x, settings);
}

}  // namespace graincal
