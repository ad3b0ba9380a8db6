#pragma once
// Particle state as structure of arrays: the force loop streams through each array.
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "numerics/vec3.hpp"

namespace graincal::native {

inline double sphere_volume_m3(double radius_m) { return 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m; }

struct Particles {
  std::vector<double> x, y, z, vx, vy, vz, wx, wy, wz, fx, fy, fz, tx, ty, tz;
  std::vector<double> radius, mass, inv_mass, inv_inertia;
  // The rigid body (native/rigid_bodies.hpp) each particle is a member of; -1: a free sphere.
  // Members of one body are never each other's contacts.
  std::vector<std::int32_t> body;
  // Changes whenever particles, radii or masses may have changed (caches of pair constants).
  std::size_t generation = 0;

  std::size_t size() const { return x.size(); }
  void add(Vec3 pos, double radius_m, double density_kg_m3);
  // Keeps particles with keep[i] != 0, in their order.
  void compact(const std::vector<char>& keep);
  // New density for every particle (material switch): mass and inertia follow.
  void set_density(double density_kg_m3);

  Vec3 pos(std::size_t i) const { return {x[i], y[i], z[i]}; }
  Vec3 vel(std::size_t i) const { return {vx[i], vy[i], vz[i]}; }
  Vec3 omega(std::size_t i) const { return {wx[i], wy[i], wz[i]}; }
  Vec3 force(std::size_t i) const { return {fx[i], fy[i], fz[i]}; }
  void set_vel(std::size_t i, Vec3 v) { vx[i] = v.x; vy[i] = v.y; vz[i] = v.z; }
  void set_omega(std::size_t i, Vec3 w) { wx[i] = w.x; wy[i] = w.y; wz[i] = w.z; }
};

}  // namespace graincal::native
