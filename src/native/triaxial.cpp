#include "native/triaxial.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/pair_coefficients.hpp"
#include "native/oedometer.hpp"
#include "native/vtk_output.hpp"

namespace graincal::native {

namespace {

constexpr double pi = std::numbers::pi;

void check(const TriaxialTest& t) {
  const TriaxialSpecimen& s = t.specimen;
  if (s.particle_count < 20) throw ConfigError("triaxial: a specimen needs at least 20 grains");
  if (!(s.mean_radius_m > 0) || !(s.density_kg_m3 > 0)) throw ConfigError("triaxial: radius and density must be > 0");
  if (!(s.radius_spread >= 0 && s.radius_spread < 0.5)) throw ConfigError("triaxial: radius_spread must be in [0, 0.5)");
  if (!(s.initial_solid_fraction > 0 && s.initial_solid_fraction <= 0.3))
    throw ConfigError("triaxial: initial_solid_fraction must be in (0, 0.3] (random insertion)");
  if (!(t.protocol.confining_pressure_pa > 0)) throw ConfigError("triaxial: confining pressure must be > 0");
  const TriaxialProtocol& p = t.protocol;
  if (!(p.strain_window_start >= 0 && p.strain_window > p.strain_window_start && p.loading_strain >= p.strain_window))
    throw ConfigError("triaxial: need 0 <= strain_window_start < strain_window <= loading_strain");
}

// Walls of the box: vertical 0 and 1 at x = min and max, 2 and 3 at y = min and max; base and
// piston at z = min and max. Inward normals, so (x, y) . n = offset on each.
struct Box {
  double x_min, x_max, y_min, y_max, z_min, z_max;
  double lx() const { return x_max - x_min; }
  double ly() const { return y_max - y_min; }
  double lz() const { return z_max - z_min; }
  double volume() const { return lx() * ly() * lz(); }
};
Box box_of(const Simulation& s) {
  const auto& w = s.vertical_walls;
  return {w[0].offset_m, -w[1].offset_m, w[2].offset_m, -w[3].offset_m, s.base.z_m, s.piston.z_m};
}

// The six walls' stresses (compression positive): x-, x+, y-, y+, z- (base), z+ (piston).
std::array<double, 6> wall_stresses(const Simulation& s) {
  const Box b = box_of(s);
  const WallLoads& l = s.loads();
  const double ax = b.ly() * b.lz(), ay = b.lx() * b.lz(), az = b.lx() * b.ly();
  return {l.vertical_n[0].x / ax, -l.vertical_n[1].x / ax, l.vertical_n[2].y / ay, -l.vertical_n[3].y / ay,
          l.base_n.z / az, -l.piston_n.z / az};
}

class TriaxialRun {
 public:
  TriaxialRun(const TriaxialTest& t, std::filesystem::path dir, const TriaxialProgressFn& progress)
      : t_(t), dir_(std::move(dir)), progress_(progress), sim_(1, 1), start_(std::chrono::steady_clock::now()) {
    const TriaxialSpecimen& s = t.specimen;
    const double r = s.mean_radius_m, r_min = r * (1 - s.radius_spread);
    const double m_mean = mean_grain_mass_kg(t);
    const double kn = t.contact.normal_stiffness_n_per_m;
    sim_ = Simulation(triaxial_timestep_s(t), kNativeSkinRadiusFraction * r_min);
    sim_.gravity_z_m_s2 = 0;
    LinearSpringProperties grains{kn, t.contact.tangential_stiffness_n_per_m(), t.contact.restitution, t.contact.friction,
                                  0.5 * m_mean};
    sim_.particle_particle = linear_pair(grains);
    LinearSpringProperties walls = grains;
    walls.friction = 0;
    walls.reference_meff_kg = m_mean;  // a wall contact's m* is the grain's mass
    wall_ = linear_pair(walls);
    chain_speed_m_s_ = chain_speed_m_s(t);
    servo_top_speed_m_s_ = servo_top_speed_m_s(t);
    result_.timestep_s = sim_.dt_s;
  }

  TriaxialResult run(const TriaxialPacking* start) {
    if (start)
      place(*start);
    else
      insert();
    compact_gas();
    settle_isotropic();
    load();
    result_.particle_count = sim_.particles.size();
    result_.wall_time_s = elapsed_s();
    if (!dir_.empty()) pvd_.write(dir_ / "vtk" / "particles.pvd");
    return result_;
  }

  TriaxialPacking jammed_gas() {
    insert();
    compact_gas();
    const Box b = box_of(sim_);
    TriaxialPacking out;
    out.side_m = b.lx();
    const Particles& q = sim_.particles;
    for (std::size_t i = 0; i < q.size(); ++i)
      out.spheres.push_back({q.x[i], q.y[i], q.z[i] - b.z_min, q.radius[i], t_.specimen.density_kg_m3});
    return out;
  }

 private:
  double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

  void step() {
    sim_.step();
    result_.max_overlap_ratio = std::max(result_.max_overlap_ratio, sim_.step_max_overlap_ratio());
    if ((++steps_ & 1023) == 0 && elapsed_s() > t_.numerics.wall_time_limit_s)
      throw std::runtime_error(fmt::format("triaxial run: wall time limit of {:g} s reached", t_.numerics.wall_time_limit_s));
  }

  void walls(double side) {
    const double half = 0.5 * side;
    sim_.base = PlaneWall{true, 0.0, 1.0, 0.0, wall_};
    sim_.piston = PlaneWall{true, side, -1.0, 0.0, wall_};
    sim_.vertical_walls = {VerticalWall{1, 0, -half, -1e30, wall_, 0}, VerticalWall{-1, 0, -half, -1e30, wall_, 0},
                           VerticalWall{0, 1, -half, -1e30, wall_, 0}, VerticalWall{0, -1, -half, -1e30, wall_, 0}};
  }

  void place(const TriaxialPacking& start) {
    walls(start.side_m);
    for (const graincal::Sphere& s : start.spheres) sim_.particles.add({s.x_m, s.y_m, s.z_m}, s.radius_m, t_.specimen.density_kg_m3);
    sim_.compute_forces();
  }

  // Random non-overlapping centres in a cube that holds the grains at the initial solid fraction.
  void insert() {
    const TriaxialSpecimen& s = t_.specimen;
    std::mt19937_64 rng(t_.packing_seed);
    std::uniform_real_distribution<double> radius(s.mean_radius_m * (1 - s.radius_spread), s.mean_radius_m * (1 + s.radius_spread));
    std::vector<double> radii(s.particle_count);
    double solid = 0;
    for (double& r : radii) {
      r = radius(rng);
      solid += sphere_volume_m3(r);
    }
    const double side = std::cbrt(solid / s.initial_solid_fraction), half = 0.5 * side;
    walls(side);
    // A cell grid of the largest diameter: each new centre is checked against its 27 cells.
    const double cell = 2 * s.mean_radius_m * (1 + s.radius_spread);
    const int n = std::max(1, static_cast<int>(side / cell));
    std::vector<std::vector<std::size_t>> cells(static_cast<std::size_t>(n) * n * n);
    const auto index = [&](double v, double lo) { return std::clamp(static_cast<int>((v - lo) / side * n), 0, n - 1); };
    std::vector<Vec3> centres;
    for (double r : radii) {
      std::uniform_real_distribution<double> xy(-half + r, half - r), z(r, side - r);
      bool placed = false;
      for (int attempt = 0; attempt < 100000 && !placed; ++attempt) {
        const Vec3 c{xy(rng), xy(rng), z(rng)};
        const int cx = index(c.x, -half), cy = index(c.y, -half), cz = index(c.z, 0);
        bool free = true;
        for (int dx = -1; dx <= 1 && free; ++dx)
          for (int dy = -1; dy <= 1 && free; ++dy)
            for (int dz = -1; dz <= 1 && free; ++dz) {
              const int ix = cx + dx, iy = cy + dy, iz = cz + dz;
              if (ix < 0 || iy < 0 || iz < 0 || ix >= n || iy >= n || iz >= n) continue;
              for (std::size_t k : cells[(static_cast<std::size_t>(ix) * n + iy) * n + iz]) {
                const Vec3 d = c - centres[k];
                const double reach = r + radii[k];
                if (dot(d, d) < reach * reach) {
                  free = false;
                  break;
                }
              }
            }
        if (!free) continue;
        cells[(static_cast<std::size_t>(cx) * n + cy) * n + cz].push_back(centres.size());
        centres.push_back(c);
        placed = true;
      }
      if (!placed) throw std::runtime_error("triaxial run: random insertion found no free place (initial_solid_fraction too high)");
    }
    for (std::size_t i = 0; i < centres.size(); ++i) sim_.particles.add(centres[i], radii[i], s.density_kg_m3);
    sim_.compute_forces();
  }

  // The servo's inward speed of one wall: proportional to its stress error within the band,
  // the top speed beyond it. The top speed is servo_speed x the contact strain scale x the chain
  // speed: a wall's damping force per contact is then 2 zeta servo_speed of the force a contact
  // carries at the pressure, whatever k_n (a faster wall reads its own damping as stress).
  double servo_speed(double stress_pa) const {
    const double p = t_.protocol.confining_pressure_pa;
    return servo_top_speed_m_s_ * std::clamp((p - stress_pa) / (p * t_.numerics.servo_band), -1.0, 1.0);
  }

  void servo_lateral(const std::array<double, 6>& s) {
    for (int w = 0; w < 4; ++w) sim_.vertical_walls[w].velocity_m_s = servo_speed(s[w]);
  }

  double unbalanced_force_ratio() const {
    const Particles& p = sim_.particles;
    double sum = 0;
    for (std::size_t i = 0; i < p.size(); ++i) sum += norm(p.force(i));
    const double d = 2 * t_.specimen.mean_radius_m;
    return sum / static_cast<double>(p.size()) / (t_.protocol.confining_pressure_pa * d * d);
  }

  void frame(const std::string& name) {
    if (dir_.empty()) return;
    std::filesystem::create_directories(dir_ / "vtk");
    write_particles_vtp(dir_ / "vtk" / name, sim_);
    pvd_.add(sim_.time_s(), name);
  }

  // Stage 1: the box shrinks at the compaction speed on every face and the centres follow it
  // affinely (no wall layer piles up) until the grains carry a fifth of the pressure.
  void compact_gas() {
    const double p = t_.protocol.confining_pressure_pa;
    const double top_speed = t_.numerics.compaction_speed_fraction * chain_speed_m_s_;
    for (;;) {
      const Box b = box_of(sim_);
      const std::array<double, 6> s = wall_stresses(sim_);
      double mean = 0;
      for (double v : s) mean += v / 6;
      if (mean >= 0.2 * p) break;
      const double fx = 1 - 2 * top_speed * sim_.dt_s / b.lx(), fz = 1 - 2 * top_speed * sim_.dt_s / b.lz();
      for (auto& w : sim_.vertical_walls) w.velocity_m_s = top_speed;
      sim_.base.velocity_z_m_s = top_speed;
      sim_.piston.velocity_z_m_s = -top_speed;
      step();
      Particles& q = sim_.particles;
      const double zc = 0.5 * (sim_.base.z_m + sim_.piston.z_m);
      for (std::size_t i = 0; i < q.size(); ++i) {
        q.x[i] *= fx;
        q.y[i] *= fx;
        q.z[i] = zc + (q.z[i] - zc) * fz;
      }
      if (steps_ > 20'000'000) throw std::runtime_error("triaxial run: the gas did not jam");
    }
  }

  // Stage 2: six servo walls, until every wall is within the tolerance and the grains at rest.
  void settle_isotropic() {
    const double p = t_.protocol.confining_pressure_pa;
    const std::size_t cap = steps_ + 20'000'000;
    for (std::size_t k = 0;; ++k) {
      const std::array<double, 6> s = wall_stresses(sim_);
      servo_lateral(s);
      sim_.base.velocity_z_m_s = servo_speed(s[4]);
      sim_.piston.velocity_z_m_s = -servo_speed(s[5]);
      if (k % 200 == 0) {
        double worst = 0;
        for (double v : s) worst = std::max(worst, std::fabs(v - p) / p);
        const double unbalanced = unbalanced_force_ratio();
        if (progress_ && k % 20000 == 0)
          progress_(fmt::format("isotropic compression: step {}, worst wall {:.2f} % off, unbalanced force {:.2e}", steps_,
                                100 * worst, unbalanced));
        if (worst < t_.numerics.stress_tolerance && unbalanced < t_.numerics.unbalanced_force_tolerance) break;
      }
      step();
      if (steps_ > cap) throw std::runtime_error("triaxial run: no isotropic equilibrium within 20 million steps");
    }
    result_.compaction_steps = steps_;
    TriaxialState& st = result_.isotropic;
    const Box b = box_of(sim_);
    st.volume_m3 = b.volume();
    const Particles& q = sim_.particles;
    double solid = 0, radius_sum = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
      solid += sphere_volume_m3(q.radius[i]);
      radius_sum += q.radius[i];
    }
    st.solid_fraction = solid / st.volume_m3;
    st.mean_radius_m = radius_sum / static_cast<double>(q.size());
    std::size_t pairs = 0;
    const NeighborList& nl = sim_.neighbors;
    for (std::size_t i = 0; i < q.size(); ++i)
      for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
        const std::size_t j = nl.partner[k];
        const Vec3 d = q.pos(i) - q.pos(j);
        if (dot(d, d) < (q.radius[i] + q.radius[j]) * (q.radius[i] + q.radius[j])) ++pairs;
      }
    st.contacts = pairs;
    st.coordination = 2.0 * static_cast<double>(pairs) / static_cast<double>(q.size());
    const std::array<double, 6> s = wall_stresses(sim_);
    for (int k = 0; k < 3; ++k) st.wall_stress_pa[k] = 0.5 * (s[2 * k] + s[2 * k + 1]);
    const std::array<double, 3> c = contact_stress_pa(sim_, st.volume_m3);
    for (int k = 0; k < 3; ++k) st.contact_stress_pa[k] = c[k];
    st.unbalanced_force_ratio = unbalanced_force_ratio();
    if (progress_)
      progress_(fmt::format("isotropic state after {} steps: solid fraction {:.4f}, coordination {:.3f}, walls {:.4g}/{:.4g}/{:.4g} kPa",
                            steps_, st.solid_fraction, st.coordination, 1e-3 * st.wall_stress_pa[0], 1e-3 * st.wall_stress_pa[1],
                            1e-3 * st.wall_stress_pa[2]));
    frame("particles_0000.vtp");
  }

  void load() {
    const Box b0 = box_of(sim_);
    const double scale = contact_strain_scale(t_);
    const double window = t_.protocol.strain_window * scale, end = t_.protocol.loading_strain * scale;
    // The end of the window after window_crossings crossings of the height at the chain speed.
    const double rate = window / (t_.protocol.window_crossings * b0.lz() / chain_speed_m_s_);
    sim_.base.velocity_z_m_s = 0;
    sim_.piston.velocity_z_m_s = -rate * b0.lz();
    const double total_steps = end / rate / sim_.dt_s;
    const std::size_t every = std::max<std::size_t>(1, static_cast<std::size_t>(total_steps / 400));
    TriaxialSeries& out = result_.loading;
    const auto sample = [&] {
      const Box b = box_of(sim_);
      const std::array<double, 6> s = wall_stresses(sim_);
      out.axial_strain.push_back((b0.lz() - b.lz()) / b0.lz());
      out.lateral_strain_x.push_back((b0.lx() - b.lx()) / b0.lx());
      out.lateral_strain_y.push_back((b0.ly() - b.ly()) / b0.ly());
      out.axial_stress_pa.push_back(0.5 * (s[4] + s[5]));
      out.lateral_stress_x_pa.push_back(0.5 * (s[0] + s[1]));
      out.lateral_stress_y_pa.push_back(0.5 * (s[2] + s[3]));
    };
    sample();
    const std::size_t first = steps_;
    for (std::size_t k = 1;; ++k) {
      servo_lateral(wall_stresses(sim_));
      step();
      if (k % every == 0) {
        sample();
        if (out.axial_strain.back() >= end) break;
        if (progress_ && k % (every * 100) == 0)
          progress_(fmt::format("axial loading: strain {:.3g} of {:.3g}", out.axial_strain.back(), end));
      }
    }
    result_.loading_steps = steps_ - first;
    frame("particles_0001.vtp");
  }

  TriaxialTest t_;
  std::filesystem::path dir_;
  TriaxialProgressFn progress_;
  Simulation sim_;
  PairCoefficients wall_;
  double chain_speed_m_s_ = 0, servo_top_speed_m_s_ = 0;
  std::size_t steps_ = 0;
  TriaxialResult result_;
  PvdSeries pvd_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace

std::array<double, 3> contact_stress_pa(const Simulation& sim, double volume_m3) {
  const Particles& p = sim.particles;
  const NeighborList& nl = sim.neighbors;
  const PairCoefficients& c = sim.particle_particle;
  std::array<double, 3> s{0, 0, 0};
  const auto add = [&](Vec3 branch, Vec3 force) {
    s[0] += branch.x * force.x;
    s[1] += branch.y * force.y;
    s[2] += branch.z * force.z;
  };
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = nl.row_start[i]; k < nl.row_start[i + 1]; ++k) {
      const std::size_t j = nl.partner[k];
      const Vec3 d = p.pos(i) - p.pos(j);
      const double r = norm(d), overlap = p.radius[i] + p.radius[j] - r;
      if (overlap <= 0) continue;
      const Vec3 shear{nl.shear_x[k], nl.shear_y[k], nl.shear_z[k]};
      add(d, (c.linear_normal_stiffness_n_per_m * overlap / r) * d - c.linear_tangential_stiffness_n_per_m * shear);
    }
  const auto wall = [&](std::size_t i, Vec3 n, double overlap, const PairCoefficients& w) {
    if (overlap > 0) add((p.radius[i] - 0.5 * overlap) * n, (w.linear_normal_stiffness_n_per_m * overlap) * n);
  };
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (sim.base.active) wall(i, {0, 0, 1}, p.radius[i] - (p.z[i] - sim.base.z_m), sim.base.coefficients);
    if (sim.piston.active) wall(i, {0, 0, -1}, p.radius[i] - (sim.piston.z_m - p.z[i]), sim.piston.coefficients);
    for (const VerticalWall& w : sim.vertical_walls)
      wall(i, {w.normal_x, w.normal_y, 0}, p.radius[i] - (p.x[i] * w.normal_x + p.y[i] * w.normal_y - w.offset_m), w.coefficients);
  }
  for (double& v : s) v /= volume_m3;
  return s;
}

TriaxialPacking jammed_gas(const TriaxialTest& test, const TriaxialProgressFn& progress) {
  check(test);
  return TriaxialRun(test, {}, progress).jammed_gas();
}

TriaxialResult run_triaxial(const TriaxialTest& test, const std::filesystem::path& work_dir,
                            const TriaxialProgressFn& progress, const TriaxialPacking* start) {
  check(test);
  return TriaxialRun(test, work_dir, progress).run(start);
}

}  // namespace graincal::native
