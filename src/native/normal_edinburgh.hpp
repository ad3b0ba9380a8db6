#pragma once
// Normal sub-model: EEPA (Thakur et al., Granular Matter 16:383-400, 2014) without adhesion and
// with exponents 1.5, term by term from /usr/include/liggghts/normal_model_edinburgh.h
// (NormalModel<EDINBURGH>::surfacesIntersect with fixKc off, limitForce and tangential_damping
// on, their defaults; f_adh = surfaceEnergy = coefficientAdhesionStiffness = 0, so k_adh = 0).
// The pair's constants come from core/eepa.hpp (with_eepa).
#include <cmath>

#include "core/pair_coefficients.hpp"
#include "native/normal_hertz.hpp"
#include "numerics/vec3.hpp"

namespace graincal::native {

// What edinburgh keeps per contact (its history values deltaMax and old_delta), zero when the
// contact opens (surfacesClose).
struct NormalHistory {
  double plastic_overlap_m = 0;   // deltaMax: the largest lambda delta so far, lambda = (1 - k1/k2)^(2/3)
  double previous_overlap_m = 0;  // old_delta: the overlap of the previous step
};

inline NormalForce edinburgh_normal(const PairCoefficients& c, double overlap_m, double reff_m, double meff_kg,
                                    double vn_m_s, NormalHistory& history) {
  NormalForce out;
  // dex = 1.5: kn = 4/3 E* sqrt(R*) (N/m^1.5), kt = St = 8 G* sqrt(R* delta).
  const double kn = 4.0 / 3.0 * c.youngs_eff_pa * std::sqrt(reff_m);
  out.kt_n_per_m = 8.0 * c.shear_eff_pa * std::sqrt(reff_m * overlap_m);
  // sidata.kn = kn: rolling_model_cdt.h then takes kn delta as the normal force, which is the
  // contact force over sqrt(delta) (delta in metres), as LIGGGHTS computes it.
  out.kn_n_per_m = kn;
  const double k1 = kn, k2 = kn * c.eepa_unloading_stiffness_ratio;
  // gamma_n = gamma_t = sqrt(4 m* kn / (1 + (pi / ln e)^2))
  const double gamma = c.eepa_damping_factor * std::sqrt(meff_kg * kn);
  out.gammat_kg_s = gamma;
  const double delta_e = overlap_m * std::sqrt(overlap_m);  // delta^dex
  const double f_loading = k1 * delta_e;
  // calculate_deltan_p_max (count_flag 0): deltaMax = max(deltaMax, lambda delta)
  double plastic = std::max(history.plastic_overlap_m, c.eepa_plastic_overlap_fraction * overlap_m);
  const double f_first = k2 * (delta_e - plastic * std::sqrt(plastic));
  // Unloaded below the plastic overlap (fTmp <= -k_adh delta^cex = 0) while the overlap grows
  // again: count_flag 1 sets deltaMax to the previous overlap and the force is recomputed
  // (goto temp_calc), so reloading starts from where the force vanished.
  const bool reload = !(f_first >= f_loading) && !(f_first > 0) && overlap_m > history.previous_overlap_m;
  plastic = reload ? history.previous_overlap_m : plastic;
  const double f_unloading = k2 * (delta_e - plastic * std::sqrt(plastic));
  // Loading while fTmp >= k1 delta^dex; else fTmp, or -k_adh delta^cex = 0 below the plastic overlap.
  const double f_contact = f_unloading >= f_loading ? f_loading : (f_unloading > 0 ? f_unloading : 0.0);
  history.plastic_overlap_m = plastic;
  history.previous_overlap_m = overlap_m;
  // Fn = Fn_contact - gamma_n vn; limitForce (k_adh = f_0 = 0) keeps Fn >= 0.
  const double fn = f_contact - gamma * vn_m_s;
  out.fn_n = fn < 0 ? 0.0 : fn;
  return out;
}

}  // namespace graincal::native
