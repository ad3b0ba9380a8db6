#pragma once
// A least-squares fit for objectives in which every run is a new draw of the noise. Where each
// candidate fills its own bed, a run is a new packing, and two runs 1e-3 apart on the unit box
// differ by the whole packing lottery, so a finite difference of two runs (numerics/
// least_squares.hpp) measures the lottery, not the slope. This search never differences two
// runs: it fits a linear model of the residual vector, r(x) = r0 + J (x - c), by least squares
// to every run inside a box of half-width w around the current centre c, moves c to the
// model's minimiser inside the box, runs a few new points there, and narrows the box once the
// centre settles. The estimate is the last model's minimiser: an average over every run near
// it, never the single luckiest run (docs/decisions/0011-regression-search.md).
#include <vector>

#include "numerics/least_squares.hpp"
#include "numerics/optimizer.hpp"

namespace graincal {

struct RegressionSearchSettings {
  int max_evaluations = 28;
  // The first box: wide enough that its star sees a weak parameter above one run's scatter.
  double initial_half_width = 0.15;  // unit box
  // The last boxes: wide enough to hold many runs (the estimate's noise falls as one over the
  // root of their number), narrow enough that a linear model holds (the curve goes as
  // G^(-2/3): over +-0.08 of a log range of 25 the linear model's bias is 0.7 % in G).
  double min_half_width = 0.08;
  double shrink = 0.7;         // the box's width factor once a step stays inside its inner half
  int points_per_round = 0;    // new runs per round after the first; 0: 2 per parameter
  double step_tolerance = 0.005;  // stop at the narrowest box once two steps in a row are shorter
};

// Minimises the sum of squares of `residuals` over [0,1]^n from `start_unit_x`. The first
// round runs the start and a star of +-w along each axis; each later round the new centre
// and points of a Sobol design in its box. The last evaluation is the estimate (`polished`).
OptimizationResult minimize_by_regression(const BatchResiduals& residuals, const std::vector<double>& start_unit_x,
                                          const RegressionSearchSettings& settings);

}  // namespace graincal
