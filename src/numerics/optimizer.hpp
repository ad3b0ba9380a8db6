#pragma once
// The optimizer sees only a function of a parameter vector in the unit box [0,1]^n
// (the parameter space maps it to physical values, log or linear). It knows nothing of DEM.
#include <functional>
#include <string>
#include <vector>


namespace graincal {

struct OptimizerSettings {
  // lm (graincal's noise-robust least squares, the default) | regression (least squares by
  // regression over every nearby run, for runs that each draw a new packing) | bobyqa |
  // neldermead | sbplx | cobyla (NLopt local) | crs2 | isres | direct (NLopt global)
  std::string algorithm = "lm";
  int max_evaluations = 40;
  double relative_x_tolerance = 1e-3;  // on the unit box
  double relative_f_tolerance = 1e-4;
  double initial_step = 0.15;          // on the unit box
  unsigned random_seed = 1;
  // Central-difference step of the identifiability Jacobian, on the unit box: large enough
  // to rise above the contact-network noise of one packing (0.03). Where the fill follows
  // the candidate parameters every step also draws a new packing, whose scatter (~3 % of
  // the peak displacement at 100 mm) needs a step of ~0.1 to rise above.
  double jacobian_step = 0.03;
};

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
