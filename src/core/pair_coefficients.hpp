#pragma once
// Per-material-pair contact coefficients, mixed and validated once before a run (the Yade
// Ip2/Law2 split: this file is the "Ip2" step; contact.hpp is the "Law2" step). The hot loop
// reads only these numbers.
#include "core/scenario.hpp"

namespace graincal {

struct PairCoefficients {
  double youngs_eff_pa = 0;  // E* (LIGGGHTS Yeff)
  double shear_eff_pa = 0;   // G* (LIGGGHTS Geff)
  double beta = 0;           // ln(e) / sqrt(ln^2(e) + pi^2), <= 0
  double friction = 0;       // mu_s (coefficientFriction)
  double rolling_friction = 0;  // mu_r (coefficientRollingFriction)
  // The damping coefficients of normal_model_hertz.h, gamma = -2 sqrt(5/6) beta sqrt(S m*), with
  // S = 2 E* sqrt(R* delta) (normal) or 8 G* sqrt(R* delta) (tangential), factor as
  // gamma = factor sqrt(m* sqrt(R* delta)): one square root per contact instead of two.
  double normal_damping_factor = 0;      // -2 sqrt(5/6) beta sqrt(2 E*)
  double tangential_damping_factor = 0;  // -2 sqrt(5/6) beta sqrt(8 G*)
  // EEPA plasticity (core/eepa.hpp: with_eepa); all zero for elastic Hertz.
  double eepa_unloading_stiffness_ratio = 0;  // k2 / k1 = 1 / (1 - lambda_p); 0: elastic
  double eepa_plastic_overlap_fraction = 0;   // (1 - k1/k2)^(2/3): plastic overlap / max overlap
  double eepa_damping_factor = 0;             // gamma_n = gamma_t = factor sqrt(m* kn)
  bool plastic() const { return eepa_unloading_stiffness_ratio > 0; }
  // SJKR cohesion (LIGGGHTS cohesionEnergyDensity); 0: none.
  double cohesion_energy_density_j_m3 = 0;
  bool cohesive() const { return cohesion_energy_density_j_m3 > 0; }
  // Linear springs (LIGGGHTS hooke/stiffness, native/normal_hooke.hpp: linear_pair); zero for
  // the Hertz family. The damping coefficients are per unit effective mass, as hooke/stiffness's
  // gamman and gammat without absolute_damping.
  double linear_normal_stiffness_n_per_m = 0;      // k_n
  double linear_tangential_stiffness_n_per_m = 0;  // k_t
  double linear_normal_damping_per_s = 0;          // gamma_n: Fn_damping = -m* gamma_n vn
  double linear_tangential_damping_per_s = 0;      // gamma_t
  bool linear() const { return linear_normal_stiffness_n_per_m > 0; }
};

// The linear spring contact of a micro-macro study: constant k_n and k_t, Coulomb friction, and
// viscous damping that gives a pair of effective mass reference_meff_kg the restitution asked
// for. Throws ConfigError for stiffnesses <= 0, restitution outside (0.05, 1] or friction < 0.
struct LinearSpringProperties {
  double normal_stiffness_n_per_m = 0;
  double tangential_stiffness_n_per_m = 0;
  double restitution = 0.5;
  double friction = 0.5;
  double reference_meff_kg = 0;
};
PairCoefficients linear_pair(const LinearSpringProperties& properties);

// Mixes two materials and a pair's properties as LIGGGHTS 3.8 does
// (src/global_properties.cpp: createYeff, createGeff, createBetaEff). Throws ConfigError for
// values LIGGGHTS rejects (0.05 < e <= 1, 0 <= nu <= 0.5) or that make no physical sense.
PairCoefficients mix_pair(const ElasticMaterial& a, const ElasticMaterial& b,
                          const PairProperties& pair);

}  // namespace graincal
