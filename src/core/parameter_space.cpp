#include "core/parameter_space.hpp"

#include "numerics/unit_box.hpp"

namespace graincal {

ParameterSpace::ParameterSpace(std::vector<FreeParameter> parameters) : parameters_(std::move(parameters)) {}

namespace {
UnitAxis axis_of(const FreeParameter& p) { return {p.lower, p.upper, p.scale == Scale::log}; }
}  // namespace

std::vector<double> ParameterSpace::to_physical(const std::vector<double>& unit_x) const {
  std::vector<double> out(parameters_.size());
  for (std::size_t k = 0; k < parameters_.size(); ++k) out[k] = value_at_unit(axis_of(parameters_[k]), unit_x[k]);
  return out;
}

std::vector<double> ParameterSpace::to_unit(const std::vector<double>& physical) const {
  std::vector<double> out(parameters_.size());
  for (std::size_t k = 0; k < parameters_.size(); ++k) out[k] = unit_of(axis_of(parameters_[k]), physical[k]);
  return out;
}

std::vector<double> ParameterSpace::start_unit() const {
  std::vector<double> start;
  for (const auto& p : parameters_) start.push_back(p.start);
  return to_unit(start);
}

Scenario ParameterSpace::apply(const Scenario& base, const std::vector<double>& physical) const {
  Scenario s = base;
  for (std::size_t k = 0; k < parameters_.size(); ++k)
    for (const auto& target : parameters_[k].targets) set_target(s, target, physical[k]);
  return s;
}

}  // namespace graincal
