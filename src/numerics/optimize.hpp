#pragma once
// The one place that picks the method an OptimizerSettings names: "lm" runs graincal's least
// squares on residual vectors (numerics/least_squares.hpp), "regression" the regression
// search on them (numerics/regression_search.hpp), any other name the NLopt method on the
// scalar objective (numerics/optimizer.hpp).
#include <vector>

#include "numerics/least_squares.hpp"
#include "numerics/optimizer.hpp"
#include "numerics/regression_search.hpp"

namespace graincal {

// An objective as both families see it. `residuals` may be empty (a scalar-only problem):
// "lm" and "regression" then run NLopt's BOBYQA on `scalar`.
struct Objective {
  BatchResiduals residuals;
  ScalarObjective scalar;
};

// Minimises over [0,1]^n from `start_unit_x`; least squares takes its budget from
// settings.max_evaluations and its other settings from `least_squares`.
OptimizationResult optimize(const Objective& objective, const std::vector<double>& start_unit_x,
                            const OptimizerSettings& settings, LeastSquaresSettings least_squares = {});

}  // namespace graincal
