#pragma once
// The fit loop: parameter vector -> replicate scenarios -> evaluator (cache, parallel) ->
// objective -> NLopt. Then uncertainty and identifiability at the optimum from a
// finite-difference Jacobian on common packing seeds, with seed scatter as the noise.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <Eigen/Dense>

#include "analysis/identifiability.hpp"
#include "core/job.hpp"
#include "evaluate/checks.hpp"
#include "evaluate/evaluator.hpp"
#include "analysis/objective.hpp"
#include "numerics/optimizer.hpp"
#include "core/parameter_space.hpp"

namespace graincal {

// What one parameter vector gave: the objective and everything needed to report it.
struct Evaluation {
  std::vector<double> unit_x;
  std::vector<double> physical;
  double objective = 0;  // the minimised value (penalty if no replicate succeeded)
  double nrmse = 0;
  bool failed = false;
  std::vector<std::string> failures;      // messages of failed replicates
  std::vector<std::string> simulation_keys;
  ObjectiveValue detail;                  // empty when failed
  std::vector<std::vector<SimulationResult>> replicates;  // [test][seed]
};

// Changes a replicate's scenario after the free parameters are applied and before its packing
// seed is set (the diagnosis adds its effects this way); empty: nothing changes.
using ScenarioAdjust = std::function<void(Scenario&)>;

// One replicate of a test at physical parameter values: the parameters applied to `base`,
// then `adjust`, then the packing seed and perturbation.
Scenario replicate_scenario(const Scenario& base, const ParameterSpace& space, const std::vector<double>& physical,
                            const ScenarioAdjust& adjust, std::uint32_t packing_seed, std::uint32_t perturbation);
// Every replicate a parameter vector runs, in evaluation order: test x packing seed x
// perturbation. Whatever runs or prefetches a job's replicates builds them here, so that the
// cache keys agree.
std::vector<Scenario> replicate_scenarios(const CalibrationJob& job, const ParameterSpace& space,
                                          const std::vector<double>& physical, const ScenarioAdjust& adjust = {});

// Evaluates parameter vectors through the evaluator; one batch runs in parallel.
class FitProblem {
 public:
  FitProblem(const CalibrationJob& job, Evaluator& evaluator, ScenarioAdjust adjust = {});
  std::vector<Evaluation> evaluate(const std::vector<std::vector<double>>& unit_points);
  // The replicate scenarios evaluate() runs for one point.
  std::vector<Scenario> scenarios(const std::vector<double>& unit_x) const;
  const ParameterSpace& space() const { return space_; }
  const CalibrationJob& job() const { return job_; }
  // Value assigned to an evaluation whose replicates all failed: worse than any curve.
  static constexpr double kFailurePenalty = 1e3;

 private:
  const CalibrationJob& job_;
  Evaluator& evaluator_;
  ParameterSpace space_;
  ScenarioAdjust adjust_;
};

struct ParameterEstimate {
  std::string name;
  double value = 0;
  double lower_95 = 0, upper_95 = 0;  // from the Fisher covariance, in the search scale
  double standard_error_unit = 0;     // in unit-box coordinates
  bool identifiable = true;
  std::string reason;                 // why it is not, if not
  std::string suggestion;             // a test that would pin it
  bool at_bound = false;              // the estimate sits on one of its bounds
};

struct CalibrationResult {
  std::vector<ParameterEstimate> parameters;
  Evaluation best;
  OptimizationResult optimization;
  std::vector<Evaluation> history;  // every evaluation in order (the optimizer's and the Jacobian's)
  nlohmann::json identifiability;
  std::vector<std::vector<RunChecks>> checks;  // [test][seed] at the optimum
  // What the user must look at before trusting the estimate (a parameter that ended on a bound).
  std::vector<std::string> warnings;
  int simulations_run = 0, cache_hits = 0;
  double wall_time_s = 0;
};

// Local identifiability at an evaluated point: a central-difference Jacobian of the residuals
// (step [optimizer] jacobian_step on the unit box, the same packing seeds) and the residual
// covariance from the seed scatter, through analyse_identifiability.

struct LocalIdentifiability {
  bool jacobian_ok = false;
  Eigen::MatrixXd jacobian;             // residuals x parameters, per unit-box range
  std::vector<Eigen::MatrixXd> replicate_jacobians;  // one per packing replicate (empty if < 2)
  Eigen::MatrixXd residual_covariance;  // Sigma (empty when the Jacobian failed)
  IdentifiabilityResult result;         // valid when jacobian_ok
  nlohmann::json json;
  std::vector<Evaluation> evaluations;  // the Jacobian's, plus then minus per parameter
};

// The residual covariance Sigma at an evaluated point (seed scatter plus a misfit floor).
Eigen::MatrixXd residual_covariance(const Evaluation& best);
LocalIdentifiability local_identifiability(FitProblem& problem, const Evaluation& best);

// A parameter whose estimate lies within this much of a bound, on the unit box, is at the bound.
inline constexpr double kAtBoundUnit = 1e-3;

// Throws ConfigError naming the first test without a measured curve.
void require_measurements(const CalibrationJob& job);

CalibrationResult calibrate(const CalibrationJob& job, Evaluator& evaluator, ProgressBoard& board);


}  // namespace graincal
