#pragma once
// The triaxial test of seeds/micro_macro_elastic_constants.txt: a cubic specimen of spheres with
// linear contact springs, compressed isotropically to the confining pressure by six
// servo-controlled frictionless walls (the paper's membrane), then loaded axially by the top
// wall at a constant rate while the four lateral walls keep the confining pressure. Young's
// modulus and Poisson's ratio come from the initial slopes (analysis/micromacro.hpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/packing.hpp"

namespace graincal {

struct TriaxialSpecimen {
  std::size_t particle_count = 5500;  // the paper's specimen
  double mean_radius_m = 1e-3;
  // Radii uniform in mean (1 - spread, 1 + spread): a monodisperse packing would crystallise.
  double radius_spread = 0.2;
  double density_kg_m3 = 2650;
  // The random gas the isotropic compression starts from.
  double initial_solid_fraction = 0.15;
};

// The contact law: linear springs (LIGGGHTS hooke/stiffness) with Coulomb friction between
// grains; the walls frictionless with the grains' k_n and k_t.
struct TriaxialContact {
  double normal_stiffness_n_per_m = 9e3;
  double stiffness_ratio = 0.5;  // k_t / k_n
  double friction = 0.5;
  double restitution = 0.3;  // of a pair of mean grains (core/pair_coefficients.hpp: linear_pair)
  double tangential_stiffness_n_per_m() const { return stiffness_ratio * normal_stiffness_n_per_m; }
};

struct TriaxialProtocol {
  double confining_pressure_pa = 100e3;
  // Strains in units of the contact strain scale p 2r / k_n (the overlap / diameter a contact
  // takes at the confining pressure): the initial slopes are fitted over [strain_window_start,
  // strain_window] of axial strain (the start leaves out the step of the top wall's damping
  // force as it sets off), and the loading stops at loading_strain.
  double strain_window_start = 0.02;
  double strain_window = 0.1;
  double loading_strain = 0.3;
  // The top wall reaches the end of the window after this many crossings of the specimen's
  // height by a wave at the chain speed 2r sqrt(k_n / m): quasi-static loading (a simple cubic
  // lattice's modulus is within 1e-4 of its springs' at 100 and 400, 1.5 % low at 20:
  // docs/decisions/0017-triaxial-micro-macro.md).
  double window_crossings = 100;
};

struct TriaxialNumerics {
  double timestep_fraction = 0.04;  // of a pair's contact time pi sqrt(m_min / (2 k_n))
  // The servo walls' top speed in units of the contact strain scale x the chain speed (their
  // damping force per contact is then 2 zeta x this of a contact's force at the pressure), and
  // the stress error (fraction of the pressure) below which the speed is proportional to it.
  double servo_speed = 0.01;
  double servo_band = 0.05;
  // The gas's affine compression until the grains carry a fifth of the pressure: the walls'
  // speed, of the chain wave speed.
  double compaction_speed_fraction = 0.002;
  double stress_tolerance = 0.01;           // equilibrium: every wall within this of the pressure
  double unbalanced_force_tolerance = 2e-3;  // and mean |net force| / (p (2r)^2) below this
  double wall_time_limit_s = 1800;
};

struct TriaxialTest {
  TriaxialSpecimen specimen;
  TriaxialContact contact;
  TriaxialProtocol protocol;
  TriaxialNumerics numerics;
  std::uint32_t packing_seed = 1;
};
nlohmann::json to_json(const TriaxialTest& test);

// A specimen's grains in the cube [-side/2, side/2]^2 x [0, side] between the six walls: a
// given start (a lattice whose moduli are known) or the jammed gas both engines start from.
struct TriaxialPacking {
  std::vector<Sphere> spheres;
  double side_m = 0;
};

// The contact strain scale p 2r / k_n of a test: the overlap / diameter of a contact carrying
// p (2r)^2, the unit of the protocol's strains.
double contact_strain_scale(const TriaxialTest& test);
// The mass of a grain of the mean radius.
double mean_grain_mass_kg(const TriaxialTest& test);
// The speed of a compression wave along a chain of mean grains, 2r sqrt(k_n / m): the time
// scale of the loading rate and of the servo walls.
double chain_speed_m_s(const TriaxialTest& test);
// The servo walls' top speed (TriaxialNumerics::servo_speed) and the top wall's loading speed
// (it reaches the end of the strain window after TriaxialProtocol::window_crossings crossings
// of the specimen's height at the chain speed, whatever the height).
double servo_top_speed_m_s(const TriaxialTest& test);
double loading_speed_m_s(const TriaxialTest& test);
// The time step: timestep_fraction of the contact time pi sqrt(m_min / (2 k_n)) of the
// smallest pair.
double triaxial_timestep_s(const TriaxialTest& test);

// The axial loading, one row per sample. Strains from the walls' positions, compression
// positive, counted from the isotropic state; stresses are the walls' normal forces over their
// faces, compression positive, each the mean of the two opposite walls.
struct TriaxialSeries {
  std::vector<double> axial_strain, lateral_strain_x, lateral_strain_y;
  std::vector<double> axial_stress_pa, lateral_stress_x_pa, lateral_stress_y_pa;
  std::size_t size() const { return axial_strain.size(); }
};

// The isotropic state before loading: what the micro-macro formulas take (N contacts in V).
// contact_stress_pa is 0 where the engine does not measure it (LIGGGHTS).
struct TriaxialState {
  double volume_m3 = 0;       // the walls' box
  double solid_fraction = 0;
  std::size_t contacts = 0;   // touching grain pairs (walls not counted)
  double coordination = 0;    // 2 contacts / grains
  double mean_radius_m = 0;
  double wall_stress_pa[3] = {0, 0, 0};         // x, y, z (each the mean of its two walls)
  double contact_stress_pa[3] = {0, 0, 0};      // Love-Weber: (1/V) sum of branch x force, x, y, z
  double unbalanced_force_ratio = 0;
};

struct TriaxialResult {
  std::size_t particle_count = 0;
  double timestep_s = 0;
  std::size_t compaction_steps = 0, loading_steps = 0;
  TriaxialState isotropic;
  TriaxialSeries loading;
  double max_overlap_ratio = 0;
  double wall_time_s = 0;
};
nlohmann::json to_json(const TriaxialResult& result);
TriaxialResult triaxial_result_from_json(const nlohmann::json& json);

}  // namespace graincal
