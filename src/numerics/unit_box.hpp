#pragma once
// The one mapping between a parameter's physical value and the optimizer's unit interval
// [0, 1]: linear between its bounds, or linear in ln(value) for a log-scaled parameter. The
// fit's parameter space (core/parameter_space.hpp) and the diagnosis's parameters
// (diagnosis/parameters.hpp) both map through it.
namespace graincal {

struct UnitAxis {
  double lower = 0, upper = 1;
  bool log_scale = false;  // needs 0 < lower < upper
};

// The unit coordinate of `value`, not clamped: a value outside the bounds maps outside [0, 1].
double unit_of(const UnitAxis& axis, double value);
// ...clamped to [0, 1], a log-scaled value below the lower bound taken at the bound.
double clamped_unit_of(const UnitAxis& axis, double value);
// The physical value at unit coordinate `u`, which is clamped to [0, 1] first.
double value_at_unit(const UnitAxis& axis, double u);

}  // namespace graincal
