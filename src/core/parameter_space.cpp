#include "core/parameter_space.hpp"

#include <algorithm>
#include <cmath>

namespace graincal {

ParameterSpace::ParameterSpace(std::vector<FreeParameter> parameters) : parameters_(std::move(parameters)) {}

std::vector<double> ParameterSpace::to_physical(const std::vector<double>& unit_x) const {
  std::vector<double> out(parameters_.size());
  for (std::size_t k = 0; k < parameters_.size(); ++k) {
    const auto& p = parameters_[k];
    const double u = std::clamp(unit_x[k], 0.0, 1.0);
    out[k] = p.scale == Scale::log ? std::exp(std::log(p.lower) + u * (std::log(p.upper) - std::log(p.lower)))
                                   : p.lower + u * (p.upper - p.lower);
  }
  return out;
}

std::vector<double> ParameterSpace::to_unit(const std::vector<double>& physical) const {
  std::vector<double> out(parameters_.size());
  for (std::size_t k = 0; k < parameters_.size(); ++k) {
    const auto& p = parameters_[k];
    out[k] = p.scale == Scale::log ? (std::log(physical[k]) - std::log(p.lower)) / (std::log(p.upper) - std::log(p.lower))
                                   : (physical[k] - p.lower) / (p.upper - p.lower);
  }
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
