#pragma once
// Tangential sub-model: Mindlin history spring, tangential damping and the Coulomb cap, term
// by term from /usr/include/liggghts/tangential_model_history.h
// (TangentialModel<TANGENTIAL_HISTORY>::surfacesIntersect).
#include "native/normal_hertz.hpp"
#include "numerics/vec3.hpp"

namespace graincal::native {

// shear_m: the contact's accumulated tangential displacement (history), updated in place.
// vtr_m_s: relative tangential velocity at the contact point; en: unit normal (j -> i).
// Returns the tangential force on i.
inline Vec3 history_tangential(const NormalForce& normal, double friction, Vec3 en,
                               Vec3 vtr_m_s, double dt_s, Vec3& shear_m) {
  // shear += vtr dt, then drop its normal part ("rotate shear displacements")
  shear_m += dt_s * vtr_m_s;
  shear_m -= dot(shear_m, en) * en;
  const double kt = normal.kt_n_per_m;
  const double shrmag = norm(shear_m);
  const Vec3 ft_spring = -kt * shear_m;             // Ft = -kt shear
  const double ft_shear = kt * shrmag;
  const double ft_friction = friction * std::fabs(normal.fn_n);  // mu |Fn|, Fn with damping
  // Coulomb cap: scale the spring force to mu |Fn| and shorten the spring to match; no
  // damping while sliding (a zero spring gives zero force). Written as selects, not
  // branches, so that the pair loop vectorises (pair_kernel.cpp).
  const bool sliding = ft_shear > ft_friction;
  const double cap = shrmag != 0.0 ? ft_friction / ft_shear : 0.0;
  const Vec3 ft_sliding = cap * ft_spring;
  const Vec3 ft_sticking = ft_spring - normal.gammat_kg_s * vtr_m_s;  // Ft -= gamma_t vtr
  const Vec3 shear_sliding = select(shrmag != 0.0, (-1.0 / kt) * ft_sliding, shear_m);
  shear_m = select(sliding, shear_sliding, shear_m);
  const Vec3 ft = select(sliding, ft_sliding, ft_sticking);
  return ft;
}

}  // namespace graincal::native
