#include "native/impact.hpp"

#include <cmath>
#include <numbers>

#include "core/eepa.hpp"
#include "core/error.hpp"
#include "native/simulation.hpp"

namespace graincal::native {

ImpactResult simulate_impact(const ImpactCase& c) {
  const ImpactSphere& a = c.sphere;
  const bool two = c.other.has_value();
  const ElasticMaterial& partner_material = two ? c.other->material : c.wall;
  const PairCoefficients elastic = mix_pair(a.material, partner_material, c.pair);
  PairCoefficients coeff = c.plasticity_ratio > 0 ? with_eepa(elastic, c.plasticity_ratio, c.pair.restitution) : elastic;
  coeff.cohesion_energy_density_j_m3 = c.cohesion_energy_density_j_m3;
  if (c.linear_normal_stiffness_n_per_m > 0) {
    if (!(c.timestep_s > 0)) throw ConfigError("impact: a linear spring case needs its timestep_s");
    coeff = impact_linear_pair(c);
  }
  const double ma = impact_sphere_mass_kg(a);
  const double reff = two ? a.radius_m * c.other->radius_m / (a.radius_m + c.other->radius_m)
                          : a.radius_m;
  const double meff = two ? ma * impact_sphere_mass_kg(*c.other) / (ma + impact_sphere_mass_kg(*c.other)) : ma;

  double dt = c.timestep_s;
  if (dt <= 0) {
    const Vec3 vrel = a.velocity_m_s - (two ? c.other->velocity_m_s : Vec3{});
    const double vn = std::fabs(vrel.z);
    if (vn <= 0) throw ConfigError("impact: give a normal approach speed or a timestep");
    dt = hertz_contact_time_s(meff, reff, coeff.youngs_eff_pa, vn) / c.steps_per_contact;
  }

  Simulation sim(dt, 0.1 * a.radius_m);
  sim.gravity_z_m_s2 = -c.gravity_m_s2;
  double z0 = a.radius_m;  // just touching
  if (c.start_at_static_overlap && !two) {
    // Hertz static overlap under the weight: m g = 4/3 E* sqrt(R) delta^(3/2)
    z0 -= std::pow(ma * c.gravity_m_s2 / (4.0 / 3.0 * coeff.youngs_eff_pa * std::sqrt(reff)),
                   2.0 / 3.0);
  }
  if (!two) z0 += c.start_gap_m;
  sim.particles.add({0, 0, z0}, a.radius_m, a.material.density_kg_m3);
  sim.particles.set_vel(0, a.velocity_m_s);
  sim.particles.set_omega(0, a.angular_velocity_rad_s);
  if (two) {
    sim.particles.add({0, 0, -c.other->radius_m}, c.other->radius_m,
                      c.other->material.density_kg_m3);
    sim.particles.set_vel(1, c.other->velocity_m_s);
    sim.particles.set_omega(1, c.other->angular_velocity_rad_s);
    sim.particle_particle = coeff;
  } else {
    sim.base = PlaneWall{true, 0.0, 1.0, 0.0, coeff};
  }

  ImpactResult res;
  res.timestep_s = dt;
  auto overlap_now = [&] {
    const Particles& p = sim.particles;
    if (!two) return p.radius[0] - p.z[0];
    const Vec3 d = p.pos(0) - p.pos(1);
    return p.radius[0] + p.radius[1] - norm(d);
  };
  sim.compute_forces();
  Vec3 impulse{};
  bool touched = false;
  // Rebound cases stop at separation; a safety bound stops a sphere that never separates.
  const long max_steps = c.duration_s > 0 ? std::lround(c.duration_s / dt)
                                          : 100L * c.steps_per_contact;
  for (long step = 0; step < max_steps; ++step) {
    sim.step();
    const double overlap = overlap_now();
    if (overlap > 0) {
      touched = true;
      res.contact_duration_s += dt;
      res.max_overlap_m = std::max(res.max_overlap_m, overlap);
      // Force of the contact on the upper sphere: total minus gravity.
      const Particles& p = sim.particles;
      impulse += dt * (p.force(0) - Vec3{0, 0, p.mass[0] * sim.gravity_z_m_s2});
    } else if (touched && c.duration_s <= 0) {
      res.separated = true;
      break;
    }
  }
  const Particles& p = sim.particles;
  res.final_overlap_m = overlap_now();
  res.velocity_m_s = p.vel(0);
  res.angular_velocity_rad_s = p.omega(0);
  if (two) res.other_velocity_m_s = p.vel(1);
  res.normal_impulse_n_s = impulse.z;
  res.tangential_impulse_n_s = std::hypot(impulse.x, impulse.y);
  return res;
}

}  // namespace graincal::native
