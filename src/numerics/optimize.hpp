#pragma once
// The one place that picks the method an OptimizerSettings names: "lm" runs graincal's least
// squares on residual vectors (numerics/least_squares.hpp), any other name the NLopt method
// on the scalar objective (numerics/optimizer.hpp).
#include <vector>

#include "numerics/least_squares.hpp"
#include "numerics/optimizer.hpp"

namespace graincal {

// An objective as both families see it. `residuals` may be empty (a scalar-only problem):
// "lm" then runs NLopt's BOBYQA on `scalar`.
struct Objective {
  BatchResiduals residuals;
  ScalarObjective scalar;
};

// Minimises over [0,1]^n from `start_unit_x`; least squares takes its budget from
// settings.max_evaluations and its other settings from `least_squares`.
OptimizationResult optimize(const Objective& objective, const std::vector<double>& start_unit_x,
                            const OptimizerSettings& settings, LeastSquaresSettings least_squares = {});

}  // namespace graincal
