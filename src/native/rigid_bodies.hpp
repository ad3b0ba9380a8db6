#pragma once
// Rigid clumps of member spheres, as LIGGGHTS `fix multisphere` moves them: each body is one
// rigid object; its members' positions and velocities follow from its pose, and the members'
// contact forces and torques add up to the body's force and torque about its centre of mass.
// The integration is that of LAMMPS `fix rigid`, on which fix multisphere builds: velocity
// Verlet for the centre of mass, half kicks of the angular momentum, and the orientation
// advanced by Richardson iteration (LAMMPS MathExtra::richardson: one full step against two
// half steps of dq/dt = 1/2 (0, omega) q, extrapolated; omega from the angular momentum at
// the half step).
#include <array>
#include <cstdint>
#include <vector>

#include "native/particles.hpp"
#include "numerics/vec3.hpp"

namespace graincal::native {

// A unit quaternion (w, x, y, z): the rotation from the body frame to the world frame.
struct Orientation {
  double w = 1, x = 0, y = 0, z = 0;
};

// Mass and principal moments of inertia of a body, its principal axes along the body frame.
struct MassProperties {
  double mass_kg = 0;
  Vec3 principal_inertia_kg_m2;
  double density_kg_m3 = 0;  // of the solid (a material switch scales mass and moments by it)
};

// Three equal spheres of radius r in a row along the body z axis, at z = -c, 0, +c with
// c = (alpha - 1) r (the LIGGGHTS template of deck_writer.cpp), of uniform density: the mass
// and moments of their union, each overlap counted once. Exact: along the axis the union's
// cross-section is the disc of the nearest sphere, whose squared radius is a quadratic in z
// on each of three pieces, so every integrand is a polynomial of degree 4 that 3-point
// Gauss-Legendre integrates exactly. alpha in [1, 3] (at 3 the spheres just touch).
MassProperties three_sphere_row_properties(double member_radius_m, double aspect_ratio, double density_kg_m3);
// The members' offsets of that row in the body frame.
std::vector<Vec3> three_sphere_row_offsets(double member_radius_m, double aspect_ratio);

struct RigidBodies {
  std::vector<Vec3> position_m, velocity_m_s, angular_momentum_kg_m2_s, omega_rad_s;
  std::vector<Orientation> orientation;
  // The rotation matrix of each orientation (column-major), kept with it: the kicks and the
  // members' placement read it instead of rebuilding it from the quaternion.
  std::vector<std::array<double, 9>> rotation;
  std::vector<Vec3> principal_inertia_kg_m2;
  std::vector<double> mass_kg, density_kg_m3;
  std::vector<Vec3> force_n, torque_n_m;  // about the centre of mass, gravity included
  // The members of body b are the particles [first_member[b], first_member[b + 1]); each
  // particle's offset from its body's centre of mass, in the body frame.
  std::vector<std::uint32_t> first_member{0};
  std::vector<Vec3> member_offset_m;

  std::size_t size() const { return mass_kg.size(); }
  bool empty() const { return mass_kg.empty(); }
  // A member's offset from its body's centre of mass in the world frame.
  Vec3 world_offset(std::size_t body, std::size_t member) const;
  double translational_kinetic_energy_j() const;
  double rotational_kinetic_energy_j() const;
  // Total linear momentum, and angular momentum about the origin (centres and spins).
  Vec3 linear_momentum() const;
  Vec3 angular_momentum_about_origin() const;
};

// Appends a body at rest and its members to `particles` (which must hold members only: every
// particle belongs to a body). Each member's mass is the body's: the contact laws take the
// body mass for the effective mass, as LIGGGHTS does for multisphere members
// (pair_gran_base.h mass_rigid, fix_wall_gran_base.h masstotal).
void add_rigid_body(RigidBodies& bodies, Particles& particles, Vec3 centre_m, Orientation orientation,
                    const std::vector<Vec3>& offsets_m, double member_radius_m, const MassProperties& properties);

// A row of three equal spheres (three_sphere_row_properties) from its members' positions, as a
// LIGGGHTS dump gives them (any order): the centre of mass is their mean, the axis joins the two
// farthest apart, the aspect ratio follows from their distance. Throws ConfigError unless there
// are three members in an evenly spaced row (the middle one within 1e-6 of the spacing of
// their mean); the caller checks that they share one radius.
void add_three_sphere_row(RigidBodies& bodies, Particles& particles, const std::vector<Vec3>& members_m,
                          double member_radius_m, double density_kg_m3);
// Uniformly random orientation from three numbers uniform in [0, 1) (Shoemake 1992).
Orientation random_orientation(double u1, double u2, double u3);
// New solid density for every body: masses, moments and the members' masses follow.
void set_body_density(RigidBodies& bodies, Particles& particles, double density_kg_m3);

// v += h F / m and L += h torque; then omega follows from L (fix rigid's half kicks).
void kick_bodies(RigidBodies& bodies, double h_s);
// x += dt v and the orientation by Richardson iteration with omega kept current.
void drift_and_rotate_bodies(RigidBodies& bodies, double dt_s);
// Members' positions (with `with_positions`), velocities v + omega x r and spins omega.
void place_members(const RigidBodies& bodies, Particles& particles, bool with_positions);
// The bodies' force and torque from their members' (the members' force arrays hold contact
// forces only) plus gravity on the body mass.
void gather_body_loads(RigidBodies& bodies, const Particles& particles, double gravity_z_m_s2);
// Keeps the bodies whose members are all kept; throws std::logic_error when `keep` would cut a
// body apart. Call before Particles::compact with the same mask.
void compact_bodies(RigidBodies& bodies, const std::vector<char>& keep);

}  // namespace graincal::native
