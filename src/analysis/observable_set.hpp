#pragma once
// The per-replicate observables of the registry (core/observable_registry.hpp), each computed
// by exactly one function of analysis/observables.hpp from one replicate (one test, one packing
// seed), SI units. "nrmse" is not among them: it is the fit objective's whole-curve distance,
// formed from all replicates of an evaluation (analysis/objective.hpp).
#include <string>

#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal {

// The value of a per-replicate observable (not "nrmse") for one simulation of `scenario` (the
// scenario with the candidate parameters applied). NaN where it cannot be formed (e.g. the
// target force was never reached). Throws std::invalid_argument for an unknown name.
double replicate_observable(const std::string& name, const SimulationResult& result, const Scenario& scenario);

}  // namespace graincal
