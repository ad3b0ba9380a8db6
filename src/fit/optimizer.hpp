#pragma once
// The optimizer sees only a function of a parameter vector in the unit box [0,1]^n
// (the parameter space maps it to physical values, log or linear). It knows nothing of DEM.
#include <functional>
#include <string>
#include <vector>

#include "core/job.hpp"

namespace graincal {


struct EvaluationRecord {
  std::vector<double> unit_x;
  double objective = 0;
};

struct OptimizationResult {
  std::vector<double> best_unit_x;
  double best_objective = 0;
  int evaluations = 0;
  std::string stop_reason;
  bool polished = false;  // the estimate comes from a regression over nearby runs
  std::vector<EvaluationRecord> history;
};

using ScalarObjective = std::function<double(const std::vector<double>& unit_x)>;

// Minimises `objective` over [0,1]^n from `start_unit_x`. An exception thrown by the
// objective stops NLopt (nlopt::forced_stop) and is rethrown here after optimize() returns.
OptimizationResult minimize(const ScalarObjective& objective, const std::vector<double>& start_unit_x,
                            const OptimizerSettings& settings);

}  // namespace graincal
