#include "diagnosis/parameters.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace graincal::diagnosis {
namespace {
void check_log_bounds(const ParamSpec& spec) {
  if (spec.lower <= 0 || spec.upper <= spec.lower)
    throw ConfigError("parameter '" + spec.name + "' is log-scaled and needs 0 < lower < upper");
}
}  // namespace

double to_unit(const ParamSpec& spec, double value) {
  double u = 0;
  if (spec.log_scale) {
    check_log_bounds(spec);
    u = (std::log(std::max(value, spec.lower)) - std::log(spec.lower)) /
        (std::log(spec.upper) - std::log(spec.lower));
  } else {
    u = (value - spec.lower) / (spec.upper - spec.lower);
  }
  return std::clamp(u, 0.0, 1.0);
}

double from_unit(const ParamSpec& spec, double unit_value) {
  const double u = std::clamp(unit_value, 0.0, 1.0);
  if (spec.log_scale) {
    check_log_bounds(spec);
    return std::exp(std::log(spec.lower) + u * (std::log(spec.upper) - std::log(spec.lower)));
  }
  return spec.lower + u * (spec.upper - spec.lower);
}

double unit_sigma_to_physical(const ParamSpec& spec, double value, double unit_sigma) {
  if (spec.log_scale) return value * std::log(spec.upper / spec.lower) * unit_sigma;
  return (spec.upper - spec.lower) * unit_sigma;
}

}  // namespace graincal::diagnosis
