#include "diagnosis/parameters.hpp"

#include <cmath>

#include "core/error.hpp"
#include "numerics/unit_box.hpp"

namespace graincal::diagnosis {
namespace {
void check_log_bounds(const ParamSpec& spec) {
  if (spec.lower <= 0 || spec.upper <= spec.lower)
    throw ConfigError("parameter '" + spec.name + "' is log-scaled and needs 0 < lower < upper");
}
}  // namespace

double to_unit(const ParamSpec& spec, double value) {
  if (spec.log_scale) check_log_bounds(spec);
  return clamped_unit_of({spec.lower, spec.upper, spec.log_scale}, value);
}

double from_unit(const ParamSpec& spec, double unit_value) {
  if (spec.log_scale) check_log_bounds(spec);
  return value_at_unit({spec.lower, spec.upper, spec.log_scale}, unit_value);
}

double unit_sigma_to_physical(const ParamSpec& spec, double value, double unit_sigma) {
  if (spec.log_scale) return value * std::log(spec.upper / spec.lower) * unit_sigma;
  return (spec.upper - spec.lower) * unit_sigma;
}

}  // namespace graincal::diagnosis
