#pragma once
// Normal sub-model: linear spring with viscous damping, term by term from
// /usr/include/liggghts/normal_model_hooke_stiffness.h (NormalModel<HOOKE_STIFFNESS>::
// surfacesIntersect with absolute_damping and limitForce off, tangential_damping on). The pair's
// constants come from core/pair_coefficients.hpp (linear_pair).
#include "core/pair_coefficients.hpp"
#include "native/normal_hertz.hpp"

namespace graincal::native {

inline NormalForce hooke_normal(const PairCoefficients& c, double overlap_m, double meff_kg, double vn_m_s) {
  NormalForce out;
  out.kn_n_per_m = c.linear_normal_stiffness_n_per_m;      // kn = k_n
  out.kt_n_per_m = c.linear_tangential_stiffness_n_per_m;  // kt = k_t
  out.gammat_kg_s = meff_kg * c.linear_tangential_damping_per_s;  // gammat = meff gamma_t
  // Fn = kn deltan - gamman vn, gamman = meff gamma_n; may go negative (limitForce off).
  out.fn_n = out.kn_n_per_m * overlap_m - meff_kg * c.linear_normal_damping_per_s * vn_m_s;
  return out;
}

}  // namespace graincal::native
