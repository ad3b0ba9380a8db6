#include "native/chamber.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/pair_coefficients.hpp"
#include "native/simulation.hpp"
#include "native/vtk_output.hpp"

namespace graincal::native {

namespace {


void check(const ChamberTest& t) {
  const CuboidChamber& c = t.chamber;
  if (t.sizes.radius_m.empty() || t.sizes.radius_m.size() != t.sizes.mass_fraction.size())
    throw ConfigError("native chamber: size distribution is empty or inconsistent");
  if (t.sizes.clumps()) throw ConfigError("native chamber: grains are spheres here (clump_aspect_ratio 1)");
  const double d = 2 * t.sizes.max_radius_m();
  if (c.thickness_m <= d)
    throw ConfigError(fmt::format("native chamber: thickness {:.4g} mm does not take a grain of {:.4g} mm",
                                  1e3 * c.thickness_m, 1e3 * d));
  if (c.pour_width_fraction * c.width_m <= d)
    throw ConfigError("native chamber: the pour's part of the width does not take a grain");
  if (c.fill_height_m > c.height_m) throw ConfigError("native chamber: fill height above the chamber");
}

class ChamberRun {
 public:
  ChamberRun(const ChamberTest& t, std::filesystem::path dir, const ProgressFn& on_progress, const KernelOptions& kernel)
      : t_(t),
        dir_(std::move(dir)),
        on_progress_(on_progress),
        sim_(chamber_timestep_s(t), kNativeSkinRadiusFraction * t.sizes.min_radius_m()),
        start_(std::chrono::steady_clock::now()) {
    const CuboidChamber& c = t.chamber;
    sim_.threads = kernel.threads;
    sim_.plain_pair_loop = kernel.plain_pair_loop;
    const PairCoefficients wall = mix_pair(t.material.particle, t.material.wall, t.material.particle_wall);
    sim_.particle_particle = mix_pair(t.material.particle, t.material.particle, t.material.particle_particle);
    sim_.base = PlaneWall{true, 0.0, 1.0, 0.0, wall};
    sim_.piston = PlaneWall{false, 0.0, -1.0, 0.0, wall};
    const double hw = 0.5 * c.width_m, ht = 0.5 * c.thickness_m;
    // Inward normals; (x, y) . n = offset on the wall.
    sim_.vertical_walls = {VerticalWall{1, 0, -hw, -1e30, wall, 0}, VerticalWall{-1, 0, -hw, -1e30, wall, 0},
                           VerticalWall{0, 1, -ht, c.wall_floor_gap_m, wall, 0},
                           VerticalWall{0, -1, -ht, c.wall_floor_gap_m, wall, 0}};
    result_.timestep_s = sim_.dt_s;
  }

  void fill() {
    for (const Sphere& s : insert_chamber_column(t_))
      sim_.particles.add({s.x_m, s.y_m, s.z_m}, s.radius_m, t_.material.particle.density_kg_m3);
    sim_.compute_forces();
    // The top of the column falls freely for sqrt(2 h / g) before it can land.
    const double fall_s = std::sqrt(2 * sim_.bed_top_m() / -sim_.gravity_z_m_s2);
    settle(fall_s, fall_s + t_.numerics.settle_time_s);
    std::vector<char> keep(sim_.particles.size());
    for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = sim_.particles.z[i] <= t_.chamber.fill_height_m;
    sim_.remove(keep);
    sim_.compute_forces();
    settle(0.1 * t_.numerics.settle_time_s, t_.numerics.settle_time_s);
    const Particles& p = sim_.particles;
    double solid = 0, mass = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      solid += sphere_volume_m3(p.radius[i]);
      mass += p.mass[i];
    }
    const CuboidChamber& c = t_.chamber;
    result_.particle_count = p.size();
    result_.particle_mass_kg = mass;
    result_.solid_volume_m3 = solid;
    result_.fill_porosity = 1 - solid / (c.width_m * c.thickness_m * c.fill_height_m);
    frame();
  }

  void compress() {
    const ChamberProtocol& pr = t_.protocol;
    const double speed = pr.lid_speed_m_s * t_.numerics.lid_speedup;
    sim_.piston.active = true;
    sim_.piston.z_m = sim_.bed_top_m() + 0.05 * t_.sizes.min_radius_m();
    sim_.piston.velocity_z_m_s = -speed;
    sim_.compute_forces();
    move_lid(Stage::approach, [&] { return lid_force_n() > 0; });
    move_lid(Stage::loading, [&] { return lid_pressure_pa() >= pr.target_pressure_pa; });
    frame();
    sim_.piston.velocity_z_m_s = speed;
    move_lid(Stage::unloading, [&] { return lid_pressure_pa() <= pr.end_pressure_pa; });
    frame();
  }

  ChamberResult finish() {
    result_.steps = static_cast<double>(steps_);
    result_.particle_steps = particle_steps_;
    result_.wall_time_s = elapsed_s();
    if (!dir_.empty()) pvd_.write(dir_ / "vtk" / "particles.pvd");
    report(Stage::unloading);
    return std::move(result_);
  }

 private:
  double lid_force_n() const { return -sim_.loads().piston_n.z; }
  double lid_pressure_pa() const { return lid_force_n() / (t_.chamber.width_m * t_.chamber.thickness_m); }

  void settle(double min_time_s, double max_time_s) {
    const double t_end = sim_.time_s() + max_time_s, t_min = sim_.time_s() + min_time_s;
    const double threshold = t_.numerics.kinetic_energy_settled_j_per_particle;
    while (sim_.time_s() < t_end) {
      advance(Stage::fill);
      if (sim_.time_s() > t_min && steps_ % 100 == 0 &&
          sim_.translational_kinetic_energy_j() < threshold * static_cast<double>(sim_.particles.size()))
        break;
    }
  }

  template <class Done>
  void move_lid(Stage stage, Done done) {
    while (!done()) {
      advance(stage);
      if (sim_.piston.z_m <= 0) throw std::runtime_error("native chamber: the lid reached the floor");
      if (stage == Stage::unloading && sim_.piston.z_m > 2 * t_.chamber.height_m)
        throw std::runtime_error("native chamber: unloading never fell to the end pressure");
    }
    output_row(stage);  // the state that ended the stage (the peak, for loading)
  }

  void advance(Stage stage) {
    sim_.step();
    ++steps_;
    particle_steps_ += static_cast<double>(sim_.particles.size());
    if (stage != Stage::fill) result_.max_overlap_ratio = std::max(result_.max_overlap_ratio, sim_.step_max_overlap_ratio());
    if (sim_.time_s() >= next_output_s_) {
      next_output_s_ += t_.numerics.output_interval_s;
      output_row(stage);
    }
  }

  void output_row(Stage stage) {
    ChamberSeries& s = result_.series;
    const WallLoads& w = sim_.loads();
    const double ke = sim_.translational_kinetic_energy_j();
    if (!std::isfinite(ke)) throw std::runtime_error("native chamber: kinetic energy is not finite");
    s.time_s.push_back(sim_.time_s());
    s.stage.push_back(static_cast<int>(stage));
    s.lid_z_m.push_back(sim_.piston.active ? sim_.piston.z_m : t_.chamber.height_m);
    s.lid_force_n.push_back(lid_force_n());
    s.base_force_n.push_back(w.base_n.z);
    double vertical = 0;
    for (int k = 0; k < ChamberSeries::kWalls; ++k) {
      const VerticalWall& wall = sim_.vertical_walls[static_cast<std::size_t>(k)];
      const Vec3& f = w.vertical_n[static_cast<std::size_t>(k)];
      s.wall_normal_force_n[k].push_back(f.x * wall.normal_x + f.y * wall.normal_y);
      vertical += f.z;
    }
    s.wall_vertical_force_n.push_back(vertical);
    s.kinetic_energy_j.push_back(ke);
    if (s.size() % 200 == 0) report(stage);
    if (elapsed_s() > t_.numerics.wall_time_limit_s)
      throw std::runtime_error(fmt::format("native chamber: wall time limit {} s exceeded", t_.numerics.wall_time_limit_s));
    // A grain that left the box (a wall passed through at too large a step) spoils every force.
    const Particles& p = sim_.particles;
    const double hw = 0.5 * t_.chamber.width_m, ht = 0.5 * t_.chamber.thickness_m;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (std::fabs(p.x[i]) > hw || std::fabs(p.y[i]) > ht || p.z[i] < 0)
        throw std::runtime_error(fmt::format("native chamber: grain {} left the box at t = {:.4g} s", i, sim_.time_s()));
  }

  void report(Stage stage) {
    if (!on_progress_) return;
    on_progress_(Progress{stage, sim_.time_s(), static_cast<double>(steps_), particle_steps_, elapsed_s(), lid_force_n(),
                          sim_.particles.size()});
  }

  void frame() {
    if (dir_.empty()) return;
    const std::string name = fmt::format("particles_{:04d}.vtp", frames_++);
    write_particles_vtp(dir_ / "vtk" / name, sim_);
    pvd_.add(sim_.time_s(), name);
  }

  double elapsed_s() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }

  const ChamberTest& t_;
  std::filesystem::path dir_;
  const ProgressFn& on_progress_;
  Simulation sim_;
  std::chrono::steady_clock::time_point start_;
  ChamberResult result_;
  PvdSeries pvd_;
  double next_output_s_ = 0;
  long steps_ = 0;
  double particle_steps_ = 0;
  int frames_ = 0;
};

}  // namespace

std::vector<Sphere> insert_chamber_column(const ChamberTest& t) {
  check(t);
  const CuboidChamber& c = t.chamber;
  const SizeDistribution& sd = t.sizes;
  std::mt19937 rng(t.packing_seed);
  std::discrete_distribution<std::size_t> pick = size_class_picker(sd);
  const ChamberPour pour = chamber_pour(t);
  std::vector<double> radii;
  double solid = 0;
  while (solid < pour.solid_m3) {
    radii.push_back(sd.radius_m[pick(rng)]);
    solid += sphere_volume_m3(radii.back());
  }
  const double pour_width = pour.width_m, top = pour.column_top_m;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Sphere> out;
  out.reserve(radii.size());
  for (const double r : radii) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000) throw std::runtime_error("native chamber fill: cannot place a grain");
      const Sphere s{-0.5 * c.width_m + r + (pour_width - 2 * r) * unit(rng), -0.5 * c.thickness_m + r + (c.thickness_m - 2 * r) * unit(rng),
                     r + (top - 2 * r) * unit(rng), r};
      const bool free = std::none_of(out.begin(), out.end(), [&](const Sphere& o) {
        const double dx = s.x_m - o.x_m, dy = s.y_m - o.y_m, dz = s.z_m - o.z_m, rs = r + o.radius_m;
        return dx * dx + dy * dy + dz * dz < rs * rs;
      });
      if (free) {
        out.push_back(s);
        break;
      }
    }
  }
  return out;
}

ChamberResult run_chamber(const ChamberTest& test, const std::filesystem::path& work_dir, const ProgressFn& on_progress,
                          const KernelOptions& kernel) {
  check(test);
  ChamberRun run(test, work_dir, on_progress, kernel);
  run.fill();
  run.compress();
  return run.finish();
}

}  // namespace graincal::native
