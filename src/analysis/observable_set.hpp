#pragma once
// The named scalar observables a sensitivity study can ask for, each computed by exactly one
// function of analysis/observables.hpp from one replicate (one test, one packing seed), SI
// units. "nrmse" is the exception: the whole-curve distance to the measured curve, the fit
// objective's nrmse (fit/objective.hpp), formed from all replicates of an evaluation.
#include <optional>
#include <string>
#include <vector>

#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal {

enum class ObservableKind {
  packing,      // the bed after filling: depends on parameters only when the fill does
  compression,  // the loading/unloading test of that bed
  fit,          // the distance to the measurement (nrmse)
};

struct ObservableInfo {
  std::string name;
  ObservableKind kind;
  std::string unit;        // SI
  std::string definition;  // the function that computes it
};

// Every known observable, in a fixed order.
const std::vector<ObservableInfo>& known_observables();
std::optional<ObservableInfo> find_observable(const std::string& name);
std::string to_string(ObservableKind kind);

// The value of a per-replicate observable (not "nrmse") for one simulation of `scenario` (the
// scenario with the candidate parameters applied). NaN where it cannot be formed (e.g. the
// target force was never reached). Throws std::invalid_argument for an unknown name.
double replicate_observable(const std::string& name, const SimulationResult& result, const Scenario& scenario);

}  // namespace graincal
