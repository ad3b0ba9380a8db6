#pragma once
// Normal sub-model: Hertz spring with the LIGGGHTS viscous damping, term by term from
// /usr/include/liggghts/normal_model_hertz.h (NormalModel<HERTZ>::surfacesIntersect).
#include <cmath>

#include "core/pair_coefficients.hpp"

namespace graincal::native {

struct NormalForce {
  double fn_n = 0;          // signed normal force along e_n (elastic + damping; may be < 0)
  double kn_n_per_m = 0;    // secant stiffness kn; kn * overlap is the elastic part
  double kt_n_per_m = 0;    // tangential stiffness, handed to the tangential sub-model
  double gammat_kg_s = 0;   // tangential damping, handed to the tangential sub-model
};

// overlap_m > 0, reff_m = R* (R_i for a wall), meff_kg = m* (m_i for a wall),
// vn_m_s = (v_i - v_j) . e_n (negative while approaching).
inline NormalForce hertz_normal(const PairCoefficients& c, double overlap_m, double reff_m,
                                double meff_kg, double vn_m_s) {
  const double sqrtval = std::sqrt(reff_m * overlap_m);  // sqrt(R* delta)
  NormalForce out;
  out.kn_n_per_m = 4.0 / 3.0 * c.youngs_eff_pa * sqrtval;  // kn = 4/3 E* sqrt(R* delta)
  out.kt_n_per_m = 8.0 * c.shear_eff_pa * sqrtval;         // kt = St = 8 G* sqrt(R* delta)
  // gamma_n = -2 sqrt(5/6) beta sqrt(Sn m*), Sn = 2 E* sqrt(R* delta); beta <= 0, so gamma_n >= 0.
  // gamma_t = -2 sqrt(5/6) beta sqrt(St m*) (tangential_damping on, the LIGGGHTS default).
  // Both as factor * sqrt(m* sqrt(R* delta)), the factors mixed once (pair_coefficients.hpp).
  const double root_mass_stiffness = std::sqrt(meff_kg * sqrtval);
  const double gamman = c.normal_damping_factor * root_mass_stiffness;
  out.gammat_kg_s = c.tangential_damping_factor * root_mass_stiffness;
  // Fn = kn delta - gamma_n vn; limitForce is off by default, so Fn may go negative.
  out.fn_n = out.kn_n_per_m * overlap_m - gamman * vn_m_s;
  return out;
}

}  // namespace graincal::native
