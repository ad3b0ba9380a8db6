#pragma once
// One contact, composed from the three sub-models (LAMMPS GRANULAR style: normal, tangential,
// rolling), with the kinematics of /usr/include/liggghts/surface_model_default.h.
// Sphere-sphere and sphere-wall share this code: a wall is j with omega_j = 0, crj = 0,
// R* = R_i and m* = m_i (fix_wall_gran_base.h sets meff = mass; the normal model reff = radi).
#include "native/cohesion_sjkr.hpp"
#include "native/normal_edinburgh.hpp"
#include "native/normal_hertz.hpp"
#include "native/normal_hooke.hpp"
#include "native/rolling_cdt.hpp"
#include "native/tangential_history.hpp"

namespace graincal::native {

struct ContactInput {
  Vec3 en;              // unit normal pointing from j (or the wall) to i
  double overlap_m;     // delta > 0
  double reff_m;        // R*
  double meff_kg;       // m*
  double cri_m, crj_m;  // contact radii r - delta/2 (crj = 0 for a wall)
  Vec3 v_rel_m_s;       // v_i - v_j (v_j: wall velocity)
  Vec3 omega_i, omega_j;
  double cohesion_area_m2 = 0;  // SJKR contact area (native/cohesion_sjkr.hpp), for cohesive pairs
};

struct ContactOutput {
  Vec3 force_i;   // force on i; j gets -force_i
  Vec3 torque_i;
  Vec3 torque_j;
  double fn_n;    // signed normal force
};

// Tangential and rolling sub-models on top of a normal force: the rest of one contact.
[[gnu::always_inline]] inline ContactOutput compose_contact(const PairCoefficients& c, const ContactInput& in,
                                                            const NormalForce& normal, double dt_s, Vec3& shear_m) {
  const Vec3 en = in.en;
  const double vn = dot(in.v_rel_m_s, en);
  const Vec3 vt = in.v_rel_m_s - vn * en;
  // surface_model_default.h: vtr = vt - delta x wr with wr = (cri w_i + crj w_j)/r,
  // i.e. vt + e_n x (cri w_i + crj w_j): the relative velocity of the contact points.
  const Vec3 vtr = vt + cross(en, in.cri_m * in.omega_i + in.crj_m * in.omega_j);
  const Vec3 ft = history_tangential(normal, c.friction, en, vtr, dt_s, shear_m);
  // tangential_model_history.h: torque_i = -cri (e_n x Ft), torque_j = -crj (e_n x Ft)
  const Vec3 en_x_ft = cross(en, ft);
  const Vec3 roll = cdt_rolling_torque(c.rolling_friction, normal.kn_n_per_m, in.overlap_m,
                                       in.reff_m, en, in.omega_i - in.omega_j);
  ContactOutput out;
  out.fn_n = normal.fn_n;
  out.force_i = normal.fn_n * en + ft;
  out.torque_i = -in.cri_m * en_x_ft - roll;
  out.torque_j = -in.crj_m * en_x_ft + roll;
  return out;
}

// Forced inline: GCC kept it out of line in the pair loop, 4 % of the native throughput (measured).
// The elastic contact: Hertz normal law.
[[gnu::always_inline]] inline ContactOutput resolve_contact(const PairCoefficients& c, const ContactInput& in,
                                     double dt_s, Vec3& shear_m) {
  const double vn = dot(in.v_rel_m_s, in.en);
  const NormalForce normal = hertz_normal(c, in.overlap_m, in.reff_m, in.meff_kg, vn);
  return compose_contact(c, in, normal, dt_s, shear_m);
}

// The plastic contact (c.plastic()): EEPA normal law with its history.
[[gnu::always_inline]] inline ContactOutput resolve_plastic_contact(const PairCoefficients& c, const ContactInput& in,
                                                                    double dt_s, Vec3& shear_m, NormalHistory& history) {
  const double vn = dot(in.v_rel_m_s, in.en);
  const NormalForce normal = edinburgh_normal(c, in.overlap_m, in.reff_m, in.meff_kg, vn, history);
  return compose_contact(c, in, normal, dt_s, shear_m);
}

// The linear spring contact (c.linear()): hooke/stiffness normal law.
[[gnu::always_inline]] inline ContactOutput resolve_linear_contact(const PairCoefficients& c, const ContactInput& in,
                                                                   double dt_s, Vec3& shear_m) {
  const double vn = dot(in.v_rel_m_s, in.en);
  const NormalForce normal = hooke_normal(c, in.overlap_m, in.meff_kg, vn);
  return compose_contact(c, in, normal, dt_s, shear_m);
}

// The cohesive contact (c.cohesive()): Hertz, then SJKR's attraction k A along e_n.
[[gnu::always_inline]] inline ContactOutput resolve_cohesive_contact(const PairCoefficients& c, const ContactInput& in,
                                                                     double dt_s, Vec3& shear_m) {
  ContactOutput out = resolve_contact(c, in, dt_s, shear_m);
  const double fn_cohesion = -c.cohesion_energy_density_j_m3 * in.cohesion_area_m2;  // Fn_coh = -k A
  out.force_i += fn_cohesion * in.en;
  out.fn_n += fn_cohesion;
  return out;
}

// Everything a contact remembers between steps (a wall contact's, one per particle and wall).
struct ContactHistory {
  Vec3 shear_m;
  NormalHistory normal;
};

// Any law, as the pair's coefficients say (walls: one branch per contact, outside any
// vectorised loop).
inline ContactOutput resolve_any_contact(const PairCoefficients& c, const ContactInput& in, double dt_s,
                                         ContactHistory& history) {
  if (c.linear()) return resolve_linear_contact(c, in, dt_s, history.shear_m);
  if (c.plastic()) return resolve_plastic_contact(c, in, dt_s, history.shear_m, history.normal);
  if (c.cohesive()) return resolve_cohesive_contact(c, in, dt_s, history.shear_m);
  return resolve_contact(c, in, dt_s, history.shear_m);
}

}  // namespace graincal::native
