#pragma once
// Named physical parameters of a diagnosis model, with bounds and the scale (log or linear)
// on which the optimizer's unit box [0,1] maps onto them. SI units throughout.
#include <map>
#include <string>
#include <vector>

namespace graincal::diagnosis {

struct ParamSpec {
  std::string name;
  std::string unit;         // SI unit, for reports ("Pa", "1", "m/N")
  double lower = 0;
  double upper = 1;
  bool log_scale = false;   // log: the unit box maps onto ln(value); needs lower > 0
  double absent = 0;        // value meaning "this effect is not there" (effects only)
  double example = 0;       // a realistic present value (the self-check plants it)
  std::string description;
  // true when the absent value lies strictly inside the bounds: the effect can then move
  // its signature features in either direction.
  bool two_sided() const { return absent > lower && absent < upper; }
};

using ParamValues = std::map<std::string, double>;

// Maps a physical value into [0,1] (clamped) and back.
double to_unit(const ParamSpec& spec, double value);
double from_unit(const ParamSpec& spec, double unit_value);

// The physical standard deviation of a parameter whose unit-box standard deviation is
// `unit_sigma`, by first-order propagation at `value` (for log scale: value * ln(hi/lo) * s).
double unit_sigma_to_physical(const ParamSpec& spec, double value, double unit_sigma);

}  // namespace graincal::diagnosis
