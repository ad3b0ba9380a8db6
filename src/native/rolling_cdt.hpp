#pragma once
// Rolling sub-model: constant directional torque (CDT), term by term from
// /usr/include/liggghts/rolling_model_cdt.h (RollingModel<ROLLING_CDT>::surfacesIntersect).
#include "numerics/vec3.hpp"

namespace graincal::native {

// Returns the torque r_torque that LIGGGHTS subtracts from i (and adds to j):
//   r_torque = mu_r (kn delta) R* w / |w|, minus its component along e_n (torsionTorque off).
// w = omega_i - omega_j for two spheres, omega_i for a wall (only its direction matters).
// The force is the elastic part kn delta only, without the normal damping.
inline Vec3 cdt_rolling_torque(double rolling_friction, double kn_n_per_m, double overlap_m,
                               double reff_m, Vec3 en, Vec3 w_rad_s) {
  const double wmag = norm(w_rad_s);
  // No spin, no torque; a select instead of a branch keeps the pair loop vectorised.
  const double factor = wmag > 0.0 ? rolling_friction * kn_n_per_m * overlap_m * reff_m / wmag : 0.0;
  Vec3 t = factor * w_rad_s;
  t -= dot(t, en) * en;
  return t;
}

}  // namespace graincal::native
