#include "numerics/unit_box.hpp"

#include <algorithm>
#include <cmath>

namespace graincal {

double unit_of(const UnitAxis& axis, double value) {
  return axis.log_scale ? (std::log(value) - std::log(axis.lower)) / (std::log(axis.upper) - std::log(axis.lower))
                        : (value - axis.lower) / (axis.upper - axis.lower);
}

double clamped_unit_of(const UnitAxis& axis, double value) {
  return std::clamp(unit_of(axis, axis.log_scale ? std::max(value, axis.lower) : value), 0.0, 1.0);
}

double value_at_unit(const UnitAxis& axis, double u) {
  const double c = std::clamp(u, 0.0, 1.0);
  return axis.log_scale ? std::exp(std::log(axis.lower) + c * (std::log(axis.upper) - std::log(axis.lower)))
                        : axis.lower + c * (axis.upper - axis.lower);
}

}  // namespace graincal
