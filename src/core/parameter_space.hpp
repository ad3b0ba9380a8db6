#pragma once
// Maps the optimizer's unit box to physical parameter values (log or linear per parameter)
// and applies a parameter vector to a scenario.
#include <vector>

#include "core/job.hpp"

namespace graincal {

class ParameterSpace {
 public:
  explicit ParameterSpace(std::vector<FreeParameter> parameters);
  std::size_t size() const { return parameters_.size(); }
  const std::vector<FreeParameter>& parameters() const { return parameters_; }
  std::vector<double> to_physical(const std::vector<double>& unit_x) const;
  std::vector<double> to_unit(const std::vector<double>& physical) const;
  std::vector<double> start_unit() const;
  Scenario apply(const Scenario& base, const std::vector<double>& physical) const;

 private:
  std::vector<FreeParameter> parameters_;
};

}  // namespace graincal
