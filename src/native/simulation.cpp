#include "native/simulation.hpp"

#include <algorithm>
#include <cmath>

#include "native/contact.hpp"
#include "native/pair_kernel.hpp"

namespace graincal::native {

namespace {

// v += f/m h, omega += torque/I h (the order within a step does not matter: no coupling).
void half_kick(Particles& p, double h) {
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double a = h * p.inv_mass[i];
    p.vx[i] += a * p.fx[i];
    p.vy[i] += a * p.fy[i];
    p.vz[i] += a * p.fz[i];
    const double b = h * p.inv_inertia[i];
    p.wx[i] += b * p.tx[i];
    p.wy[i] += b * p.ty[i];
    p.wz[i] += b * p.tz[i];
  }
}

// The overlap of a sphere (centre x, y, z, radius r) with a vertical wall and the contact
// normal from the wall to the sphere: the plane's normal where the centre is at or above the
// wall's bottom edge, else the direction from the nearest point of the edge.
struct WallTouch {
  double overlap_m;
  Vec3 normal;
};
WallTouch vertical_wall_touch(const VerticalWall& w, double x, double y, double z, double r) {
  const double d = x * w.normal_x + y * w.normal_y - w.offset_m;
  const double below = z - w.bottom_z_m;
  if (below >= 0 || d <= 0) return {r - d, {w.normal_x, w.normal_y, 0}};
  const double dist = std::sqrt(d * d + below * below);
  return {r - dist, {d * w.normal_x / dist, d * w.normal_y / dist, below / dist}};
}

// The overlap of a sphere with a strip wall and the normal from the strip's nearest point to
// the centre; `period_m` > 0: the centre's image nearest the strip's midpoint.
WallTouch strip_wall_touch(const StripWall& w, double x, double z, double r, double period_m) {
  if (period_m > 0) {
    const double mid = 0.5 * (w.z0_m + w.z1_m);
    z -= period_m * std::round((z - mid) / period_m);
  }
  const double ax = w.x1_m - w.x0_m, az = w.z1_m - w.z0_m;
  const double t = std::clamp(((x - w.x0_m) * ax + (z - w.z0_m) * az) / (ax * ax + az * az), 0.0, 1.0);
  const double dx = x - (w.x0_m + t * ax), dz = z - (w.z0_m + t * az);
  const double dist = std::sqrt(dx * dx + dz * dz);
  if (dist == 0) return {r, {0, 0, 1}};  // the centre on the strip: no direction to push along
  return {r - dist, {dx / dist, 0, dz / dist}};
}

}  // namespace

void Simulation::set_periodic_z(double low_m, double length_m) {
  neighbors.set_periodic_z(low_m, length_m);
  periodic_images_.assign(bodies.empty() ? particles.size() : bodies.size(), 0);
}

void Simulation::wrap_periodic() {
  if (!neighbors.periodic_z()) return;
  const double low = neighbors.periodic_low_m(), length = neighbors.periodic_length_m();
  Particles& p = particles;
  const std::size_t units = bodies.empty() ? p.size() : bodies.size();
  if (periodic_images_.size() != units) periodic_images_.resize(units, 0);
  for (std::size_t u = 0; u < units; ++u) {
    const double z = bodies.empty() ? p.z[u] : bodies.position_m[u].z;
    const double periods = std::floor((z - low) / length);
    if (periods == 0) continue;
    const double shift = -periods * length;
    periodic_images_[u] += static_cast<std::int64_t>(periods);
    if (bodies.empty()) {
      p.z[u] += shift;
    } else {
      bodies.position_m[u].z += shift;
      for (std::uint32_t i = bodies.first_member[u]; i < bodies.first_member[u + 1]; ++i) p.z[i] += shift;
    }
  }
}

void Simulation::resize_wall_history() {
  const std::size_t n = particles.size();
  vertical_history_.resize(vertical_walls.size());
  for (auto& h : vertical_history_)
    if (h.size() != n) h.resize(n);
  strip_history_.resize(strip_walls.size());
  for (auto& h : strip_history_)
    if (h.size() != n) h.resize(n);
  for (auto* h : {&base_history_, &side_history_, &piston_history_})
    if (h->size() != n) h->resize(n);
}

void Simulation::move_walls() {
  base.z_m += dt_s * base.velocity_z_m_s;
  piston.z_m += dt_s * piston.velocity_z_m_s;
  for (VerticalWall& w : vertical_walls)
    if (w.velocity_m_s != 0) w.offset_m += dt_s * w.velocity_m_s;
}

void Simulation::step_rigid_bodies() {
  // fix rigid initial_integrate: half kick of v and L, drift, rotation; members follow
  const double half = 0.5 * dt_s;
  kick_bodies(bodies, half);
  drift_and_rotate_bodies(bodies, dt_s);
  place_members(bodies, particles, true);
  move_walls();
  time_s_ += dt_s;
  compute_forces();
  // final_integrate: second half kick with the new loads
  kick_bodies(bodies, half);
  place_members(bodies, particles, false);
}

void Simulation::step() {
  if (!bodies.empty()) return step_rigid_bodies();
  Particles& p = particles;
  const std::size_t n = p.size();
  const double half = 0.5 * dt_s;
  // fix nve/sphere initial_integrate: half kick of v and omega, drift
  half_kick(p, half);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] += dt_s * p.vx[i];
    p.y[i] += dt_s * p.vy[i];
    p.z[i] += dt_s * p.vz[i];
  }
  // fix move/mesh moves the walls in initial_integrate as well
  move_walls();
  time_s_ += dt_s;
  compute_forces();
  // final_integrate: second half kick with the new forces
  half_kick(p, half);
}

void Simulation::compute_forces() {
  Particles& p = particles;
  const std::size_t n = p.size();
  resize_wall_history();
  if (neighbors.needs_rebuild(p)) {
    wrap_periodic();
    neighbors.build(p);
  }
  // fix gravity: on each free sphere, or on each body as a whole (gather_body_loads)
  const double member_gravity = bodies.empty() ? gravity_z_m_s2 : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    p.fx[i] = 0;
    p.fy[i] = 0;
    p.fz[i] = p.mass[i] * member_gravity;
    p.tx[i] = p.ty[i] = p.tz[i] = 0;
  }
  const double max_ratio = plain_pair_loop ? add_pair_forces_plain(particle_particle, dt_s, p, neighbors)
                                           : add_pair_forces(particle_particle, dt_s, p, neighbors, pair_scratch_, threads);
  max_overlap_ratio_ = max_ratio;
  wall_contacts();
  if (!bodies.empty()) gather_body_loads(bodies, p, gravity_z_m_s2);
}

void Simulation::update_wall_candidates() {
  WallCandidates& c = wall_candidates_;
  const double skin = neighbors.skin_m();
  bool vertical_within = c.vertical.size() == vertical_walls.size() && c.vertical_offset_m.size() == vertical_walls.size() &&
                         c.strip.size() == strip_walls.size();
  for (std::size_t w = 0; vertical_within && w < vertical_walls.size(); ++w)
    vertical_within = std::fabs(vertical_walls[w].offset_m - c.vertical_offset_m[w]) <= 0.5 * skin;
  if (c.list_build == neighbors.builds() && c.piston_active == piston.active && vertical_within &&
      std::fabs(piston.z_m - c.piston_z_m) <= 0.5 * skin && std::fabs(base.z_m - c.base_z_m) <= 0.5 * skin)
    return;
  // A particle left out has a gap above the skin now; it moves at most half the skin before the
  // pair list is rebuilt, and the piston at most half the skin before this list is: it cannot
  // touch (the same for the base, should it move). Its wall history is cleared (it has no
  // contact to remember).
  c.list_build = neighbors.builds();
  c.piston_active = piston.active;
  c.piston_z_m = piston.z_m;
  c.base_z_m = base.z_m;
  c.vertical_offset_m.resize(vertical_walls.size());
  for (std::size_t w = 0; w < vertical_walls.size(); ++w) c.vertical_offset_m[w] = vertical_walls[w].offset_m;
  const Particles& p = particles;
  auto collect = [&](std::vector<std::uint32_t>& out, std::vector<ContactHistory>& history, auto gap_of) {
    out.clear();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (gap_of(i) < skin)
        out.push_back(static_cast<std::uint32_t>(i));
      else
        history[i] = ContactHistory{};
    }
  };
  collect(c.base, base_history_, [&](std::size_t i) { return base.facing * (p.z[i] - base.z_m) - p.radius[i]; });
  collect(c.piston, piston_history_,
          [&](std::size_t i) { return piston.facing * (p.z[i] - piston.z_m) - p.radius[i]; });
  collect(c.side, side_history_, [&](std::size_t i) {
    return side.radius_m - std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]) - p.radius[i];
  });
  const double period = neighbors.periodic_z() ? neighbors.periodic_length_m() : 0.0;
  c.strip.resize(strip_walls.size());
  for (std::size_t w = 0; w < strip_walls.size(); ++w)
    collect(c.strip[w], strip_history_[w], [&](std::size_t i) {
      return -strip_wall_touch(strip_walls[w], p.x[i], p.z[i], p.radius[i], period).overlap_m;
    });
  c.vertical.resize(vertical_walls.size());
  for (std::size_t w = 0; w < vertical_walls.size(); ++w)
    collect(c.vertical[w], vertical_history_[w], [&](std::size_t i) {
      return -vertical_wall_touch(vertical_walls[w], p.x[i], p.y[i], p.z[i], p.radius[i]).overlap_m;
    });
}

void Simulation::wall_contacts() {
  Particles& p = particles;
  loads_ = WallLoads{};
  update_wall_candidates();
  // One sphere-wall contact: as a pair with j = wall (omega_j = 0, crj = 0, R* = r, m* = m).
  auto touch = [&](std::size_t i, Vec3 en, double overlap, Vec3 v_wall,
                   const PairCoefficients& coeff, ContactHistory& history) -> Vec3 {
    const double ri = p.radius[i];
    ContactInput in;
    in.en = en;
    in.overlap_m = overlap;
    in.reff_m = ri;
    in.meff_kg = p.mass[i];
    in.cri_m = ri - 0.5 * overlap;
    in.crj_m = 0;
    in.v_rel_m_s = p.vel(i) - v_wall;
    in.omega_i = p.omega(i);
    in.omega_j = Vec3{};
    if (coeff.cohesive()) in.cohesion_area_m2 = sjkr_wall_area_m2(ri, overlap);
    const ContactOutput out = resolve_any_contact(coeff, in, dt_s, history);
    p.fx[i] += out.force_i.x;
    p.fy[i] += out.force_i.y;
    p.fz[i] += out.force_i.z;
    p.tx[i] += out.torque_i.x;
    p.ty[i] += out.torque_i.y;
    p.tz[i] += out.torque_i.z;
    max_overlap_ratio_ = std::max(max_overlap_ratio_, overlap / ri);
    return out.force_i;
  };
  // Candidates in increasing order, as a loop over all particles meets them: the same sums.
  auto plane = [&](const PlaneWall& w, const std::vector<std::uint32_t>& candidates,
                   std::vector<ContactHistory>& history, Vec3& total) {
    if (!w.active) return;
    const Vec3 en{0, 0, w.facing};
    const Vec3 v_wall{0, 0, w.velocity_z_m_s};
    for (const std::uint32_t i : candidates) {
      const double overlap = p.radius[i] - w.facing * (p.z[i] - w.z_m);
      if (overlap > 0) {
        total += touch(i, en, overlap, v_wall, w.coefficients, history[i]);
      } else {
        history[i] = ContactHistory{};
      }
    }
  };
  plane(base, wall_candidates_.base, base_history_, loads_.base_n);
  plane(piston, wall_candidates_.piston, piston_history_, loads_.piston_n);
  if (side.active) {
    for (const std::uint32_t i : wall_candidates_.side) {
      const double dist = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]);
      const double overlap = dist + p.radius[i] - side.radius_m;
      if (overlap > 0 && dist > 0) {
        const Vec3 en{-p.x[i] / dist, -p.y[i] / dist, 0};  // inward: wall -> particle
        const Vec3 f = touch(i, en, overlap, Vec3{}, side.coefficients, side_history_[i]);
        loads_.side_n += f;
        loads_.side_radial_n += std::fabs(dot(f, en));
      } else {
        side_history_[i] = ContactHistory{};
      }
    }
  }
  loads_.vertical_n.assign(vertical_walls.size(), Vec3{});
  for (std::size_t w = 0; w < vertical_walls.size(); ++w) {
    const VerticalWall& wall = vertical_walls[w];
    const Vec3 v_wall = wall.velocity_m_s != 0 ? Vec3{wall.velocity_m_s * wall.normal_x, wall.velocity_m_s * wall.normal_y, 0}
                                               : Vec3{};
    for (const std::uint32_t i : wall_candidates_.vertical[w]) {
      const WallTouch t = vertical_wall_touch(wall, p.x[i], p.y[i], p.z[i], p.radius[i]);
      if (t.overlap_m > 0)
        loads_.vertical_n[w] += touch(i, t.normal, t.overlap_m, v_wall, wall.coefficients, vertical_history_[w][i]);
      else
        vertical_history_[w][i] = ContactHistory{};
    }
  }
  const double period = neighbors.periodic_z() ? neighbors.periodic_length_m() : 0.0;
  loads_.strip_n.assign(strip_walls.size(), Vec3{});
  for (std::size_t w = 0; w < strip_walls.size(); ++w)
    for (const std::uint32_t i : wall_candidates_.strip[w]) {
      const WallTouch t = strip_wall_touch(strip_walls[w], p.x[i], p.z[i], p.radius[i], period);
      if (t.overlap_m > 0)
        loads_.strip_n[w] += touch(i, t.normal, t.overlap_m, Vec3{}, strip_walls[w].coefficients, strip_history_[w][i]);
      else
        strip_history_[w][i] = ContactHistory{};
    }
}

void Simulation::remove(const std::vector<char>& keep) {
  const std::vector<std::uint32_t> old_first_member = bodies.first_member;
  if (!bodies.empty()) compact_bodies(bodies, keep);  // first: it refuses a mask that cuts a body
  resize_wall_history();
  auto compact = [&](std::vector<ContactHistory>& h) {
    std::size_t out = 0;
    for (std::size_t i = 0; i < keep.size(); ++i)
      if (keep[i]) h[out++] = h[i];
    h.resize(out);
  };
  compact(base_history_);
  compact(side_history_);
  compact(piston_history_);
  for (auto& h : vertical_history_) compact(h);
  for (auto& h : strip_history_) compact(h);
  if (!periodic_images_.empty()) {
    // per body, or per free sphere
    std::vector<std::int64_t> kept;
    if (bodies.empty()) {
      for (std::size_t i = 0; i < keep.size(); ++i)
        if (keep[i]) kept.push_back(periodic_images_[i]);
    } else {
      for (std::size_t b = 0; b + 1 < old_first_member.size(); ++b)
        if (keep[old_first_member[b]]) kept.push_back(periodic_images_[b]);
    }
    periodic_images_ = std::move(kept);
  }
  neighbors.compact(keep);
  particles.compact(keep);
  for (std::size_t b = 0; b < bodies.size(); ++b)
    for (std::uint32_t i = bodies.first_member[b]; i < bodies.first_member[b + 1]; ++i)
      particles.body[i] = static_cast<std::int32_t>(b);
}

double Simulation::translational_kinetic_energy_j() const {
  if (!bodies.empty()) return bodies.translational_kinetic_energy_j();
  const Particles& p = particles;
  double e = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i]);
  return e;
}

double Simulation::bed_top_m() const {
  const Particles& p = particles;
  double top = 0;
  for (std::size_t i = 0; i < p.size(); ++i) top = std::max(top, p.z[i] + p.radius[i]);
  return top;
}

namespace {

// Calls f(i, j_or_minus1, overlap_ratio) for every touching pair and wall contact.
template <class F>
void for_each_contact(const Simulation& s, F&& f) {
  const Particles& p = s.particles;
  const NeighborList& nl = s.neighbors;
  for (std::size_t i = 0; i + 1 < nl.row_start.size() && i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::size_t j = nl.partner[k];
      const double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j];
      const double dz = p.z[i] - p.z[j] + (nl.periodic_z() ? nl.shift_z[k] : 0.0);
      const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
      if (overlap > 0) f(i, static_cast<long>(j), overlap / std::min(p.radius[i], p.radius[j]));
    }
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double r = p.radius[i];
    for (const PlaneWall* w : {&s.base, &s.piston}) {
      const double overlap = r - w->facing * (p.z[i] - w->z_m);
      if (w->active && overlap > 0) f(i, -1L, overlap / r);
    }
    const double overlap = std::sqrt(p.x[i] * p.x[i] + p.y[i] * p.y[i]) + r - s.side.radius_m;
    if (s.side.active && overlap > 0) f(i, -1L, overlap / r);
    for (const VerticalWall& w : s.vertical_walls) {
      const double o = vertical_wall_touch(w, p.x[i], p.y[i], p.z[i], r).overlap_m;
      if (o > 0) f(i, -1L, o / r);
    }
    const double period = nl.periodic_z() ? nl.periodic_length_m() : 0.0;
    for (const StripWall& w : s.strip_walls) {
      const double o = strip_wall_touch(w, p.x[i], p.z[i], r, period).overlap_m;
      if (o > 0) f(i, -1L, o / r);
    }
  }
}

}  // namespace

double Simulation::mean_overlap_ratio() const {
  double sum = 0;
  std::size_t count = 0;
  for_each_contact(*this, [&](std::size_t, long, double ratio) {
    sum += ratio;
    ++count;
  });
  return count ? sum / static_cast<double>(count) : 0;
}

std::vector<int> Simulation::coordination() const {
  std::vector<int> z(particles.size(), 0);
  for_each_contact(*this, [&](std::size_t i, long j, double) {
    ++z[i];
    if (j >= 0) ++z[static_cast<std::size_t>(j)];
  });
  return z;
}

}  // namespace graincal::native
