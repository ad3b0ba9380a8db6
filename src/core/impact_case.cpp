#include "core/impact_case.hpp"

#include <cmath>
#include <numbers>

namespace graincal {

double hertz_contact_time_s(double meff, double reff, double yeff, double v) {
  return 2.868 * std::pow(meff * meff / (reff * yeff * yeff * v), 0.2);
}

double hertz_max_overlap_m(double meff, double reff, double yeff, double v) {
  return std::pow(15.0 * meff * v * v / (16.0 * yeff * std::sqrt(reff)), 0.4);
}

double impact_sphere_mass_kg(const ImpactSphere& s) {
  return s.material.density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * std::pow(s.radius_m, 3);
}

PairCoefficients impact_linear_pair(const ImpactCase& c) {
  const double ma = impact_sphere_mass_kg(c.sphere);
  const double meff = c.other ? ma * impact_sphere_mass_kg(*c.other) / (ma + impact_sphere_mass_kg(*c.other)) : ma;
  return linear_pair({c.linear_normal_stiffness_n_per_m, c.linear_tangential_stiffness_n_per_m, c.pair.restitution,
                      c.pair.static_friction, meff});
}

}  // namespace graincal
