#include "native/particles.hpp"

#include <numbers>
#include <stdexcept>

namespace graincal::native {

namespace {

template <class T>
void compact_vector(std::vector<T>& v, const std::vector<char>& keep) {
  std::size_t out = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (keep[i]) v[out++] = v[i];
  v.resize(out);
}

}  // namespace

void Particles::add(Vec3 p, double radius_m, double density_kg_m3) {
  ++generation;
  for (auto* v : {&vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz}) v->push_back(0);
  x.push_back(p.x);
  y.push_back(p.y);
  z.push_back(p.z);
  radius.push_back(radius_m);
  mass.push_back(0);
  inv_mass.push_back(0);
  inv_inertia.push_back(0);
  body.push_back(-1);
  const std::size_t i = size() - 1;
  const double m = density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
  mass[i] = m;
  inv_mass[i] = 1.0 / m;
  inv_inertia[i] = 1.0 / (0.4 * m * radius_m * radius_m);  // solid sphere: I = 2/5 m r^2
}

void Particles::compact(const std::vector<char>& keep) {
  ++generation;
  for (auto* v : {&x, &y, &z, &vx, &vy, &vz, &wx, &wy, &wz, &fx, &fy, &fz, &tx, &ty, &tz,
                  &radius, &mass, &inv_mass, &inv_inertia})
    compact_vector(*v, keep);
  compact_vector(body, keep);
}

void Particles::set_density(double density_kg_m3) {
  for (const std::int32_t b : body)
    if (b >= 0) throw std::logic_error("Particles::set_density: a rigid body's members take their mass from the body");
  ++generation;
  for (std::size_t i = 0; i < size(); ++i) {
    const double r = radius[i];
    mass[i] = density_kg_m3 * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    inv_mass[i] = 1.0 / mass[i];
    inv_inertia[i] = 1.0 / (0.4 * mass[i] * r * r);
  }
}

}  // namespace graincal::native
