// Rigid 3-sphere clumps in the native kernel (native/rigid_bodies.hpp) against physics: the
// union's mass properties against closed forms, the free symmetric top against its analytic
// precession, a collision against the conservation of momentum and angular momentum, and a
// clump at rest on the base against its weight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/pair_coefficients.hpp"
#include "core/scenario.hpp"
#include "native/oedometer.hpp"
#include "native/rigid_bodies.hpp"
#include "native/simulation.hpp"
#include "../common/small_oedometer.hpp"
#include "../common/expect_config_error.hpp"

using namespace graincal;
using namespace graincal::native;
using graincal::test_support::expect_config_error;

namespace {

const ElasticMaterial sunflower{"sunflower", 11e6, 0.4, 759};
const ElasticMaterial steel{"steel", 79e9, 0.3, 7850};
constexpr double kMemberRadius = 2e-3;

double sphere_mass(double r, double density) { return density * 4.0 / 3.0 * std::numbers::pi * r * r * r; }

// The Rayleigh time step of the member spheres (as the decks take it), at a fifth, over
// sqrt(3) for clumps (deck_writer.cpp: a clump can touch with three members at once).
double clump_timestep_s() {
  const double nu = sunflower.poisson_ratio;
  const double rayleigh = std::numbers::pi * kMemberRadius * std::sqrt(sunflower.density_kg_m3 / sunflower.shear_modulus_pa) /
                          (0.1631 * nu + 0.8766);
  return 0.2 * rayleigh / std::sqrt(3.0);
}

void add_clump(Simulation& sim, Vec3 centre, Orientation q, double aspect_ratio) {
  add_rigid_body(sim.bodies, sim.particles, centre, q, three_sphere_row_offsets(kMemberRadius, aspect_ratio),
                 kMemberRadius, three_sphere_row_properties(kMemberRadius, aspect_ratio, sunflower.density_kg_m3));
}


// Rotation of v about the unit axis u by angle a (Rodrigues).
Vec3 rotated(Vec3 v, Vec3 u, double a) {
  return std::cos(a) * v + std::sin(a) * cross(u, v) + (1 - std::cos(a)) * dot(u, v) * u;
}

}  // namespace

TEST(NativeClumps, MassPropertiesOfTheUnionMatchClosedForms) {
  const double r = kMemberRadius, rho = sunflower.density_kg_m3, ms = sphere_mass(r, rho);
  // The quadrature is exact for its degree-4 integrands: only rounding is left (1e-12).
  const MassProperties sphere = three_sphere_row_properties(r, 1.0, rho);
  EXPECT_NEAR(sphere.mass_kg, ms, 1e-12 * ms);
  for (double moment : {sphere.principal_inertia_kg_m2.x, sphere.principal_inertia_kg_m2.y, sphere.principal_inertia_kg_m2.z})
    EXPECT_NEAR(moment, 0.4 * ms * r * r, 1e-12 * ms * r * r);
  // alpha = 3: three spheres that just touch, centres 2r apart (parallel axis theorem).
  const MassProperties apart = three_sphere_row_properties(r, 3.0, rho);
  EXPECT_NEAR(apart.mass_kg, 3 * ms, 1e-12 * ms);
  EXPECT_NEAR(apart.principal_inertia_kg_m2.z, 3 * 0.4 * ms * r * r, 1e-12 * ms * r * r);
  EXPECT_NEAR(apart.principal_inertia_kg_m2.x, 3 * 0.4 * ms * r * r + 2 * ms * 4 * r * r, 1e-12 * ms * r * r);
  // In between, the volume of the inclusion-exclusion formula the deck writer sizes clumps by.
  for (double alpha : {1.3, 2.0, 2.7}) {
    const MassProperties p = three_sphere_row_properties(r, alpha, rho);
    EXPECT_NEAR(p.mass_kg, rho * clump_volume_factor(alpha) * r * r * r, 1e-12 * p.mass_kg) << alpha;
    EXPECT_GT(p.principal_inertia_kg_m2.x, p.principal_inertia_kg_m2.z) << alpha;  // a rod: easiest about its axis
  }
  EXPECT_THROW(three_sphere_row_properties(r, 3.5, rho), std::invalid_argument);
  EXPECT_THROW(three_sphere_row_properties(r, 0.9, rho), std::invalid_argument);
}

TEST(NativeClumps, AFreeSymmetricTopPrecessesAboutItsAngularMomentum) {
  // Euler's equations of a torque-free symmetric top: L is constant and the symmetry axis
  // turns about it at Omega = |L| / I_transverse; the rotational energy is constant.
  Simulation sim(clump_timestep_s(), 0.4 * kMemberRadius);
  sim.gravity_z_m_s2 = 0;
  const double alpha = 2.0;
  add_clump(sim, {0, 0, 0.05}, {}, alpha);
  RigidBodies& b = sim.bodies;
  const Vec3 inertia = b.principal_inertia_kg_m2[0];
  b.angular_momentum_kg_m2_s[0] = {inertia.x * 40.0, 0, inertia.z * 120.0};  // rad/s: a fast spin off the axis
  kick_bodies(b, 0.0);  // omega from L
  place_members(b, sim.particles, true);
  sim.compute_forces();
  const Vec3 l = b.angular_momentum_kg_m2_s[0];
  const double l_norm = norm(l), energy = b.rotational_kinetic_energy_j();
  const Vec3 axis0 = (1.0 / norm(b.world_offset(0, 2))) * b.world_offset(0, 2);
  const int steps = 20000;
  for (int k = 0; k < steps; ++k) sim.step();
  const double t = steps * sim.dt_s, precession = l_norm / inertia.x * t;
  ASSERT_GT(precession, 2 * std::numbers::pi);  // more than one turn
  const Vec3 expected = rotated(axis0, (1.0 / l_norm) * l, precession);
  const Vec3 axis = (1.0 / norm(b.world_offset(0, 2))) * b.world_offset(0, 2);
  const double axis_error = norm(axis - expected), energy_error = std::fabs(b.rotational_kinetic_energy_j() / energy - 1);
  std::printf("precession %.2f rad in %d steps (omega dt %.1e): axis error %.2e, energy error %.2e\n", precession,
              steps, norm(b.omega_rad_s[0]) * sim.dt_s, axis_error, energy_error);
  // The Richardson step is second order: with omega dt ~ 1e-3, a phase error of order
  // (omega dt)^2 per radian over some 15 rad, below 1e-4; the energy changes only through the
  // orientation's error. A wrong sign or a first-order step misses both by orders of magnitude.
  EXPECT_LT(axis_error, 1e-4);
  EXPECT_LT(energy_error, 1e-6);
  EXPECT_NEAR(norm(b.angular_momentum_kg_m2_s[0]), l_norm, 1e-14 * l_norm);  // no torque, no kick
  EXPECT_EQ(sim.neighbors.partner.size(), 0u);  // a body's own members are never a pair
}

TEST(NativeClumps, ACollisionOfTwoClumpsConservesMomentumAndLosesEnergy) {
  Simulation sim(clump_timestep_s(), 0.4 * kMemberRadius);
  sim.gravity_z_m_s2 = 0;
  sim.particle_particle = mix_pair(sunflower, sunflower, {0.5, 0.5, 0.05});
  const double alpha = 1.8, s = std::sqrt(0.5);
  add_clump(sim, {-6e-3, 0, 0}, {s, s, 0, 0}, alpha);      // axis along y
  add_clump(sim, {6e-3, 1.5e-3, 0}, {s, 0, s, 0}, alpha);  // axis along x, off the line of centres
  RigidBodies& b = sim.bodies;
  b.velocity_m_s = {{0.4, 0, 0}, {-0.4, 0, 0.1}};
  b.angular_momentum_kg_m2_s[0] = {0, 0, 30 * b.principal_inertia_kg_m2[0].x};
  kick_bodies(b, 0.0);
  place_members(b, sim.particles, true);
  sim.compute_forces();
  const Vec3 p0 = b.linear_momentum(), l0 = b.angular_momentum_about_origin();
  const double e0 = b.translational_kinetic_energy_j() + b.rotational_kinetic_energy_j();
  // The largest terms the sums are made of: each step's two kicks round them at machine epsilon.
  double p_scale = 0, l_scale = 0;
  for (std::size_t k = 0; k < b.size(); ++k) {
    p_scale += b.mass_kg[k] * norm(b.velocity_m_s[k]);
    l_scale += norm(b.position_m[k]) * b.mass_kg[k] * norm(b.velocity_m_s[k]) + norm(b.angular_momentum_kg_m2_s[k]);
  }
  const int steps = 6000;
  double max_overlap = 0;
  for (int k = 0; k < steps; ++k) {
    sim.step();
    max_overlap = std::max(max_overlap, sim.step_max_overlap_ratio());
  }
  const double e1 = b.translational_kinetic_energy_j() + b.rotational_kinetic_energy_j();
  std::printf("max overlap %.2e of r; energy %.3e -> %.3e J; |dp| %.1e of %.1e, |dL| %.1e of %.1e\n", max_overlap, e0,
              e1, norm(b.linear_momentum() - p0), p_scale, norm(b.angular_momentum_about_origin() - l0), l_scale);
  ASSERT_GT(max_overlap, 1e-4);  // they did collide
  EXPECT_GT(norm(b.position_m[1] - b.position_m[0]), 2 * alpha * kMemberRadius);  // and parted again
  // Each contact force acts on both bodies at one point and the rolling torques are couples,
  // so momentum and angular momentum about the origin change only by rounding: at most a few
  // ulps of the largest term per kick (bound: 4 eps per kick, 2 kicks a step, summed over the
  // steps). A force or torque missing on one side breaks it by orders of magnitude (1e-6 of
  // the terms in one contact step).
  const double eps = std::numeric_limits<double>::epsilon(), kicks = 2.0 * steps;
  EXPECT_LT(norm(b.linear_momentum() - p0), 4 * eps * kicks * p_scale);
  EXPECT_LT(norm(b.angular_momentum_about_origin() - l0), 4 * eps * kicks * l_scale);
  EXPECT_LT(e1, e0);  // restitution 0.5 and friction take energy, none is made
}

TEST(NativeClumps, AClumpComesToRestOnTheBaseCarryingItsWeight) {
  Simulation sim(clump_timestep_s(), 0.4 * kMemberRadius);
  sim.particle_particle = mix_pair(sunflower, sunflower, {0.5, 0.5, 0.05});
  sim.base.active = true;
  sim.base.z_m = 0;
  sim.base.facing = 1;
  sim.base.coefficients = mix_pair(sunflower, steel, {0.5, 0.5, 0.05});
  const double tilt = 0.3;  // rad about x: it lands on one end and topples flat
  add_clump(sim, {0, 0, 4e-3}, {std::cos(0.5 * tilt), std::sin(0.5 * tilt), 0, 0}, 2.0);
  place_members(sim.bodies, sim.particles, true);
  sim.compute_forces();
  for (int k = 0; k < 60000; ++k) sim.step();
  const RigidBodies& b = sim.bodies;
  const double weight = b.mass_kg[0] * 9.81;
  const Vec3 axis = (1.0 / norm(b.world_offset(0, 2))) * b.world_offset(0, 2);
  std::printf("after %.2f s: base force %.6e N against weight %.6e N; axis z %.1e; speed %.1e m/s\n",
              60000 * sim.dt_s, sim.loads().base_n.z, weight, axis.z, norm(b.velocity_m_s[0]));
  // At rest the base carries the weight (the damping has taken the bounce); 1e-6 of it is far
  // below what a missing member or a member's own gravity (a factor 3) would give.
  EXPECT_NEAR(sim.loads().base_n.z, weight, 1e-6 * weight);
  EXPECT_LT(std::fabs(axis.z), 1e-3);  // lying flat on its three members
  EXPECT_LT(norm(b.velocity_m_s[0]), 1e-5);
}

TEST(NativeClumps, RemovingParticlesKeepsOrDropsWholeBodies) {
  Simulation sim(clump_timestep_s(), 0.4 * kMemberRadius);
  add_clump(sim, {0, 0, 0.01}, {}, 2.0);
  add_clump(sim, {0.02, 0, 0.01}, {}, 2.0);
  sim.compute_forces();
  EXPECT_THROW(sim.remove({1, 1, 1, 1, 0, 1}), std::logic_error);
  EXPECT_EQ(sim.bodies.size(), 2u);
  sim.remove({0, 0, 0, 1, 1, 1});
  ASSERT_EQ(sim.bodies.size(), 1u);
  EXPECT_EQ(sim.particles.size(), 3u);
  EXPECT_DOUBLE_EQ(sim.bodies.position_m[0].x, 0.02);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(sim.particles.body[i], 0);
}

TEST(NativeClumps, AClumpBedFilledByMassIsCompressedInForceBalance) {
  // The small oedometer's test (about 100 grains, 40 mm) with grains as clumps of aspect
  // ratio 1.6, poured by mass as the LIGGGHTS clump deck does.
  Scenario s = test_scenarios::small_oedometer();
  s.sizes.clump_aspect_ratio = 1.6;
  s.sample_mass_kg = 0.012;
  const auto dir = std::filesystem::temp_directory_path() / "graincal_native_clumps";
  std::filesystem::remove_all(dir);
  const SimulationResult r = run_oedometer(s, dir);
  ASSERT_GT(r.series.size(), 10u);
  EXPECT_GT(r.particle_count, 40u);  // grains (bodies), as the LIGGGHTS clump deck counts them
  EXPECT_DOUBLE_EQ(r.timestep_s, timestep_s(s));  // the clump step: 1/sqrt(3) of the sphere's
  // Bodies are poured until their mass reaches the sample's: at most one grain more (the
  // largest class's volume-equivalent sphere).
  const double largest = 759.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.0035, 3);
  EXPECT_GE(r.particle_mass_kg, s.sample_mass_kg);
  EXPECT_LT(r.particle_mass_kg, s.sample_mass_kg + largest * (1 + 1e-9));
  double peak = 0;
  for (double f : r.series.piston_force_n) peak = std::max(peak, f);
  EXPECT_GE(peak, s.protocol.target_force_n);
  EXPECT_EQ(r.series.stage.back(), static_cast<int>(Stage::unloading));
  // Quasi-static: piston + weight = base + side-wall friction, over windows of 25 rows, within
  // 2 % as for spheres (NativeOedometer.ForceBalanceAtQuasiStaticStates). Gravity on each
  // member as well as on its body would be off by twice the weight, a lost member force by
  // that member's share of the load.
  const double weight = r.particle_mass_kg * 9.81;
  double down = 0, up = 0;
  int rows = 0, windows = 0;
  for (std::size_t k = 0; k < r.series.size(); ++k) {
    if (r.series.stage[k] != static_cast<int>(Stage::loading) || r.series.piston_force_n[k] < 20) continue;
    down += r.series.piston_force_n[k] + weight;
    up += r.series.base_force_n[k] + r.series.wall_vertical_force_n[k];
    if (++rows % 25 == 0) {
      EXPECT_NEAR(down, up, 0.02 * down) << "window ending at row " << k;
      down = up = 0;
      ++windows;
    }
  }
  EXPECT_GE(windows, 3);
  std::printf("%zu clumps, mass %.4f kg, porosity %.3f, peak %.1f N, %zu rows, %.1f s\n", r.particle_count,
              r.particle_mass_kg, r.fill_porosity, peak, r.series.size(), r.wall_time_s);
}

TEST(NativeClumps, ABodyIsRebuiltFromItsMembersInADump) {
  // Two bodies of a LIGGGHTS dump, members interleaved as LIGGGHTS' spatial sort leaves them.
  const auto dir = std::filesystem::temp_directory_path() / "graincal_native_clump_dump";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const double r = kMemberRadius, alpha = 1.6, c = (alpha - 1) * r;
  const Vec3 centre{0.01, -0.004, 0.02}, axis = (1.0 / std::sqrt(3.0)) * Vec3{1, 1, 1};
  {
    std::ofstream dump(dir / "packing.dump");
    dump << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n6\nITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n-1 1\n"
         << "ITEM: ATOMS id type mol x y z radius mass\n";
    const auto row = [&](int id, int mol, Vec3 x) {
      dump << id << " 1 " << mol << " " << fmt::format("{:.17g} {:.17g} {:.17g} {:.17g}", x.x, x.y, x.z, r) << " 1e-5\n";
    };
    row(5, 2, {0.03, 0, 0.01 - c});
    row(1, 1, centre + c * axis);
    row(4, 2, {0.03, 0, 0.01});
    row(3, 1, centre);
    row(6, 2, {0.03, 0, 0.01 + c});
    row(2, 1, centre - c * axis);
  }
  const std::vector<Sphere> spheres = read_liggghts_dump(dir / "packing.dump");
  ASSERT_EQ(spheres.size(), 6u);
  EXPECT_EQ(spheres[1].body_id, 1);
  EXPECT_EQ(spheres[0].body_id, 2);
  RigidBodies bodies;
  Particles particles;
  std::vector<Vec3> members;
  for (const Sphere& s : spheres)
    if (s.body_id == 1) members.push_back({s.x_m, s.y_m, s.z_m});
  add_three_sphere_row(bodies, particles, members, r, sunflower.density_kg_m3);
  // The text keeps 17 digits: the pose is rebuilt to rounding (1e-12 of the member radius).
  EXPECT_LT(norm(bodies.position_m[0] - centre), 1e-12 * r);
  const MassProperties expected = three_sphere_row_properties(r, alpha, sunflower.density_kg_m3);
  EXPECT_NEAR(bodies.mass_kg[0], expected.mass_kg, 1e-9 * expected.mass_kg);
  EXPECT_NEAR(bodies.principal_inertia_kg_m2[0].z, expected.principal_inertia_kg_m2.z, 1e-9 * expected.principal_inertia_kg_m2.z);
  for (std::size_t i = 0; i < 3; ++i)  // each member where the dump put it
    EXPECT_LT(norm(bodies.position_m[0] + bodies.world_offset(0, i) - members[i]), 1e-12 * r) << i;
  expect_config_error([&] { add_three_sphere_row(bodies, particles, {centre, centre + c * axis}, r, 759); },
                      "a clump has 2 member spheres; the native kernel's clumps are rows of three");
  expect_config_error([&] { add_three_sphere_row(bodies, particles, {centre, centre + c * axis, centre + 3 * c * axis}, r, 759); },
                      "a clump's three member spheres are not an evenly spaced row");
  // Clumps are poured by mass: a levelled bed would cut them.
  Scenario s = test_scenarios::small_oedometer();
  s.sizes.clump_aspect_ratio = 1.6;
  expect_config_error([&] { insert_random_packing(s); },
                      "native oedometer: clumps fill by mass only (sample_mass_kg): a levelled bed would cut them apart");
  std::vector<Sphere> unequal = {{0, 0, 0.01, r, 1}, {0, 0, 0.01 + c, r, 1}, {0, 0, 0.01 + 2 * c, 0.9 * r, 1}};
  s.sample_mass_kg = 0.001;
  expect_config_error([&] { run_oedometer_from_packing(s, unequal, {}); },
                      "native oedometer: the member spheres of clump 1 differ in radius");
}
