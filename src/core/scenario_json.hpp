#pragma once
// Scenario <-> JSON, so that every run folder describes itself and results can be read back.
#include <nlohmann/json.hpp>

#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal {
nlohmann::json to_json(const Scenario& scenario);
nlohmann::json to_json(const MaterialSet& material);
nlohmann::json to_json(const SimulationResult& result);
SimulationResult simulation_result_from_json(const nlohmann::json& j);
}  // namespace graincal
