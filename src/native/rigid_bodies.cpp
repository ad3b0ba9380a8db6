#include "native/rigid_bodies.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"

namespace graincal::native {

namespace {

Eigen::Quaterniond to_eigen(const Orientation& q) { return {q.w, q.x, q.y, q.z}; }
Orientation from_eigen(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }
Eigen::Vector3d to_eigen(Vec3 v) { return {v.x, v.y, v.z}; }
Vec3 from_eigen(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

std::array<double, 9> matrix_of(const Eigen::Quaterniond& q) {
  std::array<double, 9> out;
  Eigen::Map<Eigen::Matrix3d>(out.data()) = q.toRotationMatrix();
  return out;
}
Eigen::Map<const Eigen::Matrix3d> as_matrix(const std::array<double, 9>& m) { return Eigen::Map<const Eigen::Matrix3d>(m.data()); }

// omega = R I^-1 R^T L (fix rigid's mq_to_omega).
Eigen::Vector3d omega_from(const Eigen::Matrix3d& r, const Eigen::Vector3d& angular_momentum, Vec3 inertia) {
  Eigen::Vector3d body = r.transpose() * angular_momentum;
  body.x() = inertia.x > 0 ? body.x() / inertia.x : 0.0;
  body.y() = inertia.y > 0 ? body.y() / inertia.y : 0.0;
  body.z() = inertia.z > 0 ? body.z() / inertia.z : 0.0;
  return r * body;
}

// q + h (1/2 (0, omega) q), normalised.
Eigen::Quaterniond advanced(const Eigen::Quaterniond& q, const Eigen::Vector3d& omega, double h) {
  const Eigen::Quaterniond rate = Eigen::Quaterniond(0, omega.x(), omega.y(), omega.z()) * q;
  Eigen::Quaterniond out;
  out.coeffs() = q.coeffs() + 0.5 * h * rate.coeffs();
  return out.normalized();
}

}  // namespace

MassProperties three_sphere_row_properties(double r, double aspect_ratio, double density_kg_m3) {
  if (!(aspect_ratio >= 1.0 && aspect_ratio <= 3.0) || !(r > 0) || !(density_kg_m3 > 0))
    throw std::invalid_argument("three_sphere_row_properties: needs r > 0, density > 0 and aspect ratio in [1, 3]");
  const double c = (aspect_ratio - 1.0) * r;
  // The pieces of the axis and the centre of the sphere whose disc is the cross-section there.
  struct Piece {
    double from, to, centre;
  };
  const std::array<Piece, 3> pieces{{{-c - r, -0.5 * c, -c}, {-0.5 * c, 0.5 * c, 0.0}, {0.5 * c, c + r, c}}};
  // 3-point Gauss-Legendre on [-1, 1].
  const double node = std::sqrt(0.6);
  const std::array<double, 3> nodes{-node, 0.0, node}, weights{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double volume = 0, axial = 0, transverse = 0;  // per unit density
  for (const Piece& piece : pieces) {
    const double half = 0.5 * (piece.to - piece.from), mid = 0.5 * (piece.to + piece.from);
    for (std::size_t k = 0; k < 3; ++k) {
      const double z = mid + half * nodes[k], w = half * weights[k];
      const double rho2 = r * r - (z - piece.centre) * (z - piece.centre);  // disc radius squared
      volume += w * std::numbers::pi * rho2;
      axial += w * 0.5 * std::numbers::pi * rho2 * rho2;                          // disc: m rho^2 / 2
      transverse += w * std::numbers::pi * (0.25 * rho2 * rho2 + rho2 * z * z);  // m rho^2 / 4 + m z^2
    }
  }
  return {density_kg_m3 * volume, {density_kg_m3 * transverse, density_kg_m3 * transverse, density_kg_m3 * axial},
          density_kg_m3};
}

std::vector<Vec3> three_sphere_row_offsets(double r, double aspect_ratio) {
  const double c = (aspect_ratio - 1.0) * r;
  return {{0, 0, -c}, {0, 0, 0}, {0, 0, c}};
}

Vec3 RigidBodies::world_offset(std::size_t body, std::size_t member) const {
  return from_eigen(to_eigen(orientation[body]) * to_eigen(member_offset_m[member]));
}

double RigidBodies::translational_kinetic_energy_j() const {
  double e = 0;
  for (std::size_t b = 0; b < size(); ++b) e += 0.5 * mass_kg[b] * dot(velocity_m_s[b], velocity_m_s[b]);
  return e;
}

double RigidBodies::rotational_kinetic_energy_j() const {
  double e = 0;
  for (std::size_t b = 0; b < size(); ++b) e += 0.5 * dot(omega_rad_s[b], angular_momentum_kg_m2_s[b]);
  return e;
}

Vec3 RigidBodies::linear_momentum() const {
  Vec3 p;
  for (std::size_t b = 0; b < size(); ++b) p += mass_kg[b] * velocity_m_s[b];
  return p;
}

Vec3 RigidBodies::angular_momentum_about_origin() const {
  Vec3 l;
  for (std::size_t b = 0; b < size(); ++b)
    l += cross(position_m[b], mass_kg[b] * velocity_m_s[b]) + angular_momentum_kg_m2_s[b];
  return l;
}

void add_rigid_body(RigidBodies& bodies, Particles& particles, Vec3 centre_m, Orientation orientation,
                    const std::vector<Vec3>& offsets_m, double member_radius_m, const MassProperties& properties) {
  if (particles.size() != bodies.first_member.back())
    throw std::logic_error("add_rigid_body: the particles hold spheres that belong to no body");
  const auto b = static_cast<std::int32_t>(bodies.size());
  const Eigen::Quaterniond q = to_eigen(orientation).normalized();
  bodies.position_m.push_back(centre_m);
  bodies.velocity_m_s.push_back({});
  bodies.angular_momentum_kg_m2_s.push_back({});
  bodies.omega_rad_s.push_back({});
  bodies.orientation.push_back(from_eigen(q));
  bodies.rotation.push_back(matrix_of(q));
  bodies.principal_inertia_kg_m2.push_back(properties.principal_inertia_kg_m2);
  bodies.mass_kg.push_back(properties.mass_kg);
  bodies.density_kg_m3.push_back(properties.density_kg_m3);
  bodies.force_n.push_back({});
  bodies.torque_n_m.push_back({});
  for (const Vec3& offset : offsets_m) {
    particles.add(centre_m + from_eigen(q * to_eigen(offset)), member_radius_m, 1.0);
    const std::size_t i = particles.size() - 1;
    particles.mass[i] = properties.mass_kg;
    particles.inv_mass[i] = 0;     // members are not integrated one by one
    particles.inv_inertia[i] = 0;
    particles.body[i] = b;
    bodies.member_offset_m.push_back(offset);
  }
  bodies.first_member.push_back(static_cast<std::uint32_t>(particles.size()));
}

void add_three_sphere_row(RigidBodies& bodies, Particles& particles, const std::vector<Vec3>& members_m,
                          double member_radius_m, double density_kg_m3) {
  if (members_m.size() != 3)
    throw ConfigError(fmt::format("a clump has {} member spheres; the native kernel's clumps are rows of three", members_m.size()));
  const Vec3 centre = (1.0 / 3.0) * (members_m[0] + members_m[1] + members_m[2]);
  std::size_t a = 0, b = 1;  // the two members farthest apart: the ends of the row
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = i + 1; j < 3; ++j)
      if (norm(members_m[i] - members_m[j]) > norm(members_m[a] - members_m[b])) a = i, b = j;
  const Vec3 span = members_m[b] - members_m[a];
  const double spacing = 0.5 * norm(span);
  const std::size_t middle = 3 - a - b;
  if (norm(members_m[middle] - centre) > 1e-6 * std::max(spacing, member_radius_m))
    throw ConfigError("a clump's three member spheres are not an evenly spaced row");
  const Eigen::Quaterniond q = spacing > 0 ? Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), to_eigen(span))
                                           : Eigen::Quaterniond::Identity();
  std::vector<Vec3> offsets;
  for (const Vec3& m : members_m) offsets.push_back(from_eigen(q.conjugate() * to_eigen(m - centre)));
  const double aspect_ratio = std::min(3.0, 1.0 + spacing / member_radius_m);
  add_rigid_body(bodies, particles, centre, from_eigen(q), offsets, member_radius_m,
                 three_sphere_row_properties(member_radius_m, aspect_ratio, density_kg_m3));
}

Orientation random_orientation(double u1, double u2, double u3) {
  const double a = std::sqrt(1 - u1), b = std::sqrt(u1), t1 = 2 * std::numbers::pi * u2, t2 = 2 * std::numbers::pi * u3;
  return {b * std::cos(t2), a * std::sin(t1), a * std::cos(t1), b * std::sin(t2)};
}

void set_body_density(RigidBodies& bodies, Particles& particles, double density_kg_m3) {
  ++particles.generation;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const double factor = density_kg_m3 / bodies.density_kg_m3[b];
    bodies.mass_kg[b] *= factor;
    bodies.principal_inertia_kg_m2[b] = factor * bodies.principal_inertia_kg_m2[b];
    bodies.angular_momentum_kg_m2_s[b] = factor * bodies.angular_momentum_kg_m2_s[b];  // the spin stays
    bodies.density_kg_m3[b] = density_kg_m3;
    for (std::uint32_t i = bodies.first_member[b]; i < bodies.first_member[b + 1]; ++i) particles.mass[i] = bodies.mass_kg[b];
  }
}

void kick_bodies(RigidBodies& bodies, double h_s) {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    bodies.velocity_m_s[b] += (h_s / bodies.mass_kg[b]) * bodies.force_n[b];
    bodies.angular_momentum_kg_m2_s[b] += h_s * bodies.torque_n_m[b];
    bodies.omega_rad_s[b] = from_eigen(omega_from(as_matrix(bodies.rotation[b]), to_eigen(bodies.angular_momentum_kg_m2_s[b]),
                                                  bodies.principal_inertia_kg_m2[b]));
  }
}

void drift_and_rotate_bodies(RigidBodies& bodies, double dt_s) {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    bodies.position_m[b] += dt_s * bodies.velocity_m_s[b];
    const Eigen::Quaterniond q = to_eigen(bodies.orientation[b]);
    const Eigen::Vector3d l = to_eigen(bodies.angular_momentum_kg_m2_s[b]);
    const Vec3 inertia = bodies.principal_inertia_kg_m2[b];
    const Eigen::Vector3d omega = to_eigen(bodies.omega_rad_s[b]);
    // Richardson iteration: the full step, two half steps (omega from L at the half), and
    // their extrapolation 2 q_half - q_full, normalised.
    const Eigen::Quaterniond full = advanced(q, omega, dt_s);
    Eigen::Quaterniond half = advanced(q, omega, 0.5 * dt_s);
    half = advanced(half, omega_from(half.toRotationMatrix(), l, inertia), 0.5 * dt_s);
    Eigen::Quaterniond next;
    next.coeffs() = 2.0 * half.coeffs() - full.coeffs();
    next.normalize();
    bodies.orientation[b] = from_eigen(next);
    bodies.rotation[b] = matrix_of(next);
    bodies.omega_rad_s[b] = from_eigen(omega_from(as_matrix(bodies.rotation[b]), l, inertia));
  }
}

void place_members(const RigidBodies& bodies, Particles& p, bool with_positions) {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const Eigen::Map<const Eigen::Matrix3d> r = as_matrix(bodies.rotation[b]);
    const Vec3 centre = bodies.position_m[b], v = bodies.velocity_m_s[b], w = bodies.omega_rad_s[b];
    for (std::uint32_t i = bodies.first_member[b]; i < bodies.first_member[b + 1]; ++i) {
      const Vec3 arm = from_eigen(r * to_eigen(bodies.member_offset_m[i]));
      if (with_positions) {
        p.x[i] = centre.x + arm.x;
        p.y[i] = centre.y + arm.y;
        p.z[i] = centre.z + arm.z;
      }
      p.set_vel(i, v + cross(w, arm));
      p.set_omega(i, w);
    }
  }
}

void gather_body_loads(RigidBodies& bodies, const Particles& p, double gravity_z_m_s2) {
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    Vec3 f{0, 0, bodies.mass_kg[b] * gravity_z_m_s2}, t;
    for (std::uint32_t i = bodies.first_member[b]; i < bodies.first_member[b + 1]; ++i) {
      const Vec3 arm = p.pos(i) - bodies.position_m[b];
      f += p.force(i);
      t += cross(arm, p.force(i)) + Vec3{p.tx[i], p.ty[i], p.tz[i]};
    }
    bodies.force_n[b] = f;
    bodies.torque_n_m[b] = t;
  }
}

void compact_bodies(RigidBodies& bodies, const std::vector<char>& keep) {
  RigidBodies kept;
  for (std::size_t b = 0; b < bodies.size(); ++b) {
    const std::uint32_t first = bodies.first_member[b], last = bodies.first_member[b + 1];
    std::size_t members_kept = 0;
    for (std::uint32_t i = first; i < last; ++i) members_kept += keep[i] ? 1 : 0;
    if (members_kept == 0) continue;
    if (members_kept != last - first) throw std::logic_error("compact_bodies: the mask cuts a rigid body apart");
    kept.position_m.push_back(bodies.position_m[b]);
    kept.velocity_m_s.push_back(bodies.velocity_m_s[b]);
    kept.angular_momentum_kg_m2_s.push_back(bodies.angular_momentum_kg_m2_s[b]);
    kept.omega_rad_s.push_back(bodies.omega_rad_s[b]);
    kept.orientation.push_back(bodies.orientation[b]);
    kept.rotation.push_back(bodies.rotation[b]);
    kept.principal_inertia_kg_m2.push_back(bodies.principal_inertia_kg_m2[b]);
    kept.mass_kg.push_back(bodies.mass_kg[b]);
    kept.density_kg_m3.push_back(bodies.density_kg_m3[b]);
    kept.force_n.push_back(bodies.force_n[b]);
    kept.torque_n_m.push_back(bodies.torque_n_m[b]);
    for (std::uint32_t i = first; i < last; ++i) kept.member_offset_m.push_back(bodies.member_offset_m[i]);
    kept.first_member.push_back(kept.first_member.back() + (last - first));
  }
  bodies = std::move(kept);
}

}  // namespace graincal::native
