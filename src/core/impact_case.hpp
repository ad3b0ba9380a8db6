#pragma once
// Single-contact experiments for verification (Chung & Ooi, Granular Matter 13:643-656,
// 2011): a sphere hitting a second sphere or a flat wall, and a sphere sliding or rolling on
// a wall under gravity. The contact normal is +z: the wall is the plane z = 0; a second
// sphere sits below the first, touching it at z = 0. Both engines run the same case
// (native/impact.hpp, liggghts/impact_deck.hpp).
#include <optional>

#include "core/pair_coefficients.hpp"
#include "core/scenario.hpp"
#include "numerics/vec3.hpp"

namespace graincal {

struct ImpactSphere {
  double radius_m = 0;
  ElasticMaterial material;
  Vec3 velocity_m_s;           // approach: negative z for the upper sphere
  Vec3 angular_velocity_rad_s;
};

struct ImpactCase {
  ImpactSphere sphere;                // the upper sphere
  std::optional<ImpactSphere> other;  // absent: the sphere hits the wall
  ElasticMaterial wall;
  PairProperties pair;
  // > 0: the EEPA contact law with this plasticity ratio (core/eepa.hpp); the
  // pair's restitution is then edinburgh's own (no Hertz-damping conversion).
  double plasticity_ratio = 0;
  // > 0: SJKR cohesion with this energy density on the contact (cohesion_model_sjkr.h).
  double cohesion_energy_density_j_m3 = 0;
  // > 0: linear springs (LIGGGHTS hooke/stiffness, core/pair_coefficients.hpp linear_pair) with
  // these k_n and k_t, damped so that the case's own pair (m*) rebounds at pair.restitution;
  // the case then needs its timestep_s (no Hertz contact time).
  double linear_normal_stiffness_n_per_m = 0;
  double linear_tangential_stiffness_n_per_m = 0;
  double gravity_m_s2 = 0;     // magnitude, along -z
  double duration_s = 0;       // > 0: run this long (sliding/rolling); 0: until separation
  double timestep_s = 0;       // 0: Hertz contact time / steps_per_contact
  int steps_per_contact = 2000;
  bool start_at_static_overlap = false;  // resting on the wall under gravity from the start
  // > 0: the sphere starts this far above touching the wall and falls onto it, so the contact
  // begins on an ordinary step. LIGGGHTS computes the forces of a run's set-up pass without
  // updating contact history, so a contact present at set-up with zero history gets the
  // tangential damping -gamma_t v_t uncapped for the first half step (tangential_model_history.h:
  // shrmag = 0 takes the damping branch); sliding cases start with a gap to avoid it.
  double start_gap_m = 0;
};

struct ImpactResult {
  double contact_duration_s = 0;  // time with overlap > 0 (first contact)
  double max_overlap_m = 0;
  double final_overlap_m = 0;     // at the end of the run (a resting sphere's)
  Vec3 velocity_m_s;              // of the upper sphere at the end (rebound or after duration)
  Vec3 angular_velocity_rad_s;
  Vec3 other_velocity_m_s;
  double normal_impulse_n_s = 0;      // integral of the normal force on the upper sphere
  double tangential_impulse_n_s = 0;  // |integral of the tangential force|
  double timestep_s = 0;
  bool separated = false;
};

// A sphere's mass, density x 4/3 pi r^3 (both engines' impact runs use this one).
double impact_sphere_mass_kg(const ImpactSphere& sphere);

// The linear spring pair of a case with linear stiffnesses (effective mass: the two spheres',
// or the sphere's on the wall).
PairCoefficients impact_linear_pair(const ImpactCase& c);

// Analytic Hertz results for an elastic normal impact at relative speed v (Chung & Ooi
// eqs. for tests 1-2; Johnson, Contact Mechanics, 1985, sec. 11.4).
// t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)
double hertz_contact_time_s(double meff_kg, double reff_m, double youngs_eff_pa, double v_m_s);
// delta_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)
double hertz_max_overlap_m(double meff_kg, double reff_m, double youngs_eff_pa, double v_m_s);

}  // namespace graincal
