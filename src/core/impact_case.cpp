#include "core/impact_case.hpp"

#include <cmath>

namespace graincal {

double hertz_contact_time_s(double meff, double reff, double yeff, double v) {
  return 2.868 * std::pow(meff * meff / (reff * yeff * yeff * v), 0.2);
}

double hertz_max_overlap_m(double meff, double reff, double yeff, double v) {
  return std::pow(15.0 * meff * v * v / (16.0 * yeff * std::sqrt(reff)), 0.4);
}

}  // namespace graincal
