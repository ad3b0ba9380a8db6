#include "numerics/optimizer.hpp"

#include <exception>
#include <stdexcept>

#include <nlopt.hpp>

#include "numerics/error.hpp"

namespace graincal {
namespace {

nlopt::algorithm algorithm_from_name(const std::string& name) {
  // "lm" and "regression" need residual vectors (numerics/optimize.hpp); a scalar objective uses BOBYQA.
  if (name == "bobyqa" || name == "lm" || name == "regression") return nlopt::LN_BOBYQA;
  if (name == "neldermead") return nlopt::LN_NELDERMEAD;
  if (name == "sbplx") return nlopt::LN_SBPLX;
  if (name == "cobyla") return nlopt::LN_COBYLA;
  if (name == "crs2") return nlopt::GN_CRS2_LM;
  if (name == "isres") return nlopt::GN_ISRES;
  if (name == "direct") return nlopt::GN_DIRECT_L;
  throw ConfigError("unknown optimizer algorithm '" + name +
                    "' (expected bobyqa, neldermead, sbplx, cobyla, crs2, isres or direct)");
}

struct Trap {
  const ScalarObjective* objective;
  std::exception_ptr error;
  OptimizationResult* result;
};

double trampoline(unsigned n, const double* x, double* /*grad*/, void* data) {
  auto* trap = static_cast<Trap*>(data);
  std::vector<double> unit_x(x, x + n);
  try {
    const double value = (*trap->objective)(unit_x);
    trap->result->history.push_back({unit_x, value});
    if (trap->result->history.size() == 1 || value < trap->result->best_objective) {
      trap->result->best_objective = value;
      trap->result->best_unit_x = unit_x;
    }
    return value;
  } catch (...) {
    // NLopt swallows foreign exceptions: keep it, stop, rethrow after optimize().
    trap->error = std::current_exception();
    throw nlopt::forced_stop();
  }
}

std::string describe(nlopt::result code) {
  switch (code) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "objective reached stop value";
    case nlopt::FTOL_REACHED: return "relative objective tolerance reached";
    case nlopt::XTOL_REACHED: return "relative parameter tolerance reached";
    case nlopt::MAXEVAL_REACHED: return "maximum evaluations reached";
    case nlopt::MAXTIME_REACHED: return "maximum time reached";
    default: return "nlopt code " + std::to_string(static_cast<int>(code));
  }
}

}  // namespace

OptimizationResult minimize(const ScalarObjective& objective, const std::vector<double>& start_unit_x,
                            const OptimizerSettings& settings) {
  const auto n = static_cast<unsigned>(start_unit_x.size());
  if (n == 0) throw ConfigError("the optimizer needs at least one free parameter");
  nlopt::algorithm algorithm = algorithm_from_name(settings.algorithm);
  // BOBYQA needs at least two dimensions; one free parameter uses a bounded simplex.
  if (n == 1 && algorithm == nlopt::LN_BOBYQA) algorithm = nlopt::LN_SBPLX;
  nlopt::opt opt(algorithm, n);
  opt.set_lower_bounds(std::vector<double>(n, 0.0));
  opt.set_upper_bounds(std::vector<double>(n, 1.0));
  opt.set_maxeval(settings.max_evaluations);
  opt.set_xtol_rel(settings.relative_x_tolerance);
  opt.set_ftol_rel(settings.relative_f_tolerance);
  if (algorithm == nlopt::GN_CRS2_LM || algorithm == nlopt::GN_ISRES) nlopt::srand(settings.random_seed);
  else opt.set_initial_step(std::vector<double>(n, settings.initial_step));

  OptimizationResult result;
  Trap trap{&objective, nullptr, &result};
  opt.set_min_objective(trampoline, &trap);
  std::vector<double> x = start_unit_x;
  for (auto& v : x) v = v < 0 ? 0 : (v > 1 ? 1 : v);
  double f = 0;
  nlopt::result code = nlopt::FAILURE;
  try {
    code = opt.optimize(x, f);
  } catch (const nlopt::forced_stop&) {
    code = nlopt::FORCED_STOP;
  } catch (const nlopt::roundoff_limited&) {
    code = nlopt::ROUNDOFF_LIMITED;
  }
  if (trap.error) std::rethrow_exception(trap.error);
  result.evaluations = static_cast<int>(result.history.size());
  result.stop_reason = code == nlopt::ROUNDOFF_LIMITED ? "roundoff limited" : describe(code);
  return result;
}

}  // namespace graincal
