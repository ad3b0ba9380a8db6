#include "native/dryer.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "core/flow_record.hpp"
#include "core/pair_coefficients.hpp"
#include "native/vtk_output.hpp"
#include "numerics/error.hpp"

namespace graincal::native {

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

Orientation multiply(const Orientation& a, const Orientation& b) {
  return {a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z, a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
          a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x, a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w};
}

double distance_to_baffle(const DryerChannel& c, std::size_t k, double x, double z) {
  const double x0 = 0, z0 = c.baffle_root_z_m(k), x1 = c.baffle_tip_x_m(), z1 = c.baffle_tip_z_m(k);
  const double ax = x1 - x0, az = z1 - z0;
  const double s = std::clamp(((x - x0) * ax + (z - z0) * az) / (ax * ax + az * az), 0.0, 1.0);
  return std::hypot(x - (x0 + s * ax), z - (z0 + s * az));
}

// The pour: grains lying along x (tilted by up to 20 degrees about y and 8 about z, so that the
// lattice does not survive the fall) on a lattice of sites, layer by layer from the floor, the
// sites within reach of a baffle left out.
void place_grains(Simulation& sim, const DryerTest& t, std::size_t count) {
  const DryerChannel& c = t.channel;
  const double r = t.grain.member_radius_m, half_length = t.grain.clump_aspect_ratio * r;
  const MassProperties props =
      three_sphere_row_properties(r, t.grain.clump_aspect_ratio, t.material.particle.density_kg_m3);
  const std::vector<Vec3> offsets = three_sphere_row_offsets(r, t.grain.clump_aspect_ratio);
  std::mt19937_64 rng(t.packing_seed);
  std::uniform_real_distribution<double> pitch(-20 * kDegree, 20 * kDegree), yaw(-8 * kDegree, 8 * kDegree);
  auto sites = [](double lo, double hi, double pitch_m) {
    const auto n = static_cast<std::size_t>(std::floor((hi - lo) / pitch_m)) + 1;
    std::vector<double> v;
    for (std::size_t k = 0; k < n; ++k) v.push_back(n == 1 ? 0.5 * (lo + hi) : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(n - 1));
    return v;
  };
  const std::vector<double> xs = sites(1.1 * half_length, c.width_m - 1.1 * half_length, 2.2 * half_length);
  const std::vector<double> ys = sites(1.15 * r, c.depth_m - 1.15 * r, 2.3 * r);
  const double layer = 3.0 * r;
  std::size_t placed = 0;
  for (double z = 1.5 * r; placed < count; z += layer)
    for (double x : xs)
      for (double y : ys) {
        if (placed == count) return;
        bool clear = true;
        for (std::size_t k = 0; k < c.baffle_count && clear; ++k)
          clear = distance_to_baffle(c, k, x, z) > 1.15 * half_length;
        if (!clear) continue;
        const double theta = 0.5 * (90 * kDegree + pitch(rng)), phi = 0.5 * yaw(rng);
        const Orientation q = multiply({std::cos(phi), 0, 0, std::sin(phi)}, {std::cos(theta), 0, std::sin(theta), 0});
        add_rigid_body(sim.bodies, sim.particles, {x, y, z}, q, offsets, r, props);
        ++placed;
      }
}

}  // namespace

void add_dryer_walls(Simulation& sim, const DryerTest& t) {
  const DryerChannel& c = t.channel;
  const ElasticMaterial grain = dryer_flow_particle(t);
  const PairProperties& pw = t.material.particle_wall;
  const PairCoefficients steel = mix_pair(grain, t.material.wall, {pw.restitution, t.grain_wall_friction, pw.rolling_friction});
  const PairCoefficients smooth = mix_pair(grain, t.material.wall, {pw.restitution, 0.0, 0.0});
  sim.vertical_walls = {VerticalWall{1, 0, 0, -1e30, steel, 0}, VerticalWall{-1, 0, -c.width_m, -1e30, smooth, 0},
                        VerticalWall{0, 1, 0, -1e30, smooth, 0}, VerticalWall{0, -1, -c.depth_m, -1e30, smooth, 0}};
  sim.strip_walls.clear();
  for (std::size_t k = 0; k < c.baffle_count; ++k)
    sim.strip_walls.push_back({0, c.baffle_root_z_m(k), c.baffle_tip_x_m(), c.baffle_tip_z_m(k), steel});
}

void write_dryer_channel_vtk(const DryerTest& t, const DryerResult& result, const std::filesystem::path& vtk_dir) {
  const DryerChannel& c = t.channel;
  const double w = c.width_m, d = c.depth_m, height = c.height_m();
  std::vector<Polygon3> walls;
  walls.push_back({{{0, 0, 0}, {0, d, 0}, {0, d, height}, {0, 0, height}}, 0});  // steel wall
  walls.push_back({{{w, 0, 0}, {w, d, 0}, {w, d, height}, {w, 0, height}}, 1});  // plane of symmetry
  for (std::size_t k = 0; k < c.baffle_count; ++k) {
    const double x1 = c.baffle_tip_x_m(), z0 = c.baffle_root_z_m(k), z1 = c.baffle_tip_z_m(k);
    walls.push_back({{{0, 0, z0}, {0, d, z0}, {x1, d, z1}, {x1, 0, z1}}, 2});
  }
  write_polygons_vtp(vtk_dir / "channel.vtp", walls);
  write_flow_field_vti(vtk_dir / "flow_field.vti", result.field, d, t.flow.dead_speed_fraction * result.mean_grain_speed_m_s);
}

DryerResult run_dryer(const DryerTest& t, const std::filesystem::path& work_dir, const DryerProgressFn& progress) {
  if (const auto problem = find_dryer_problem(t))
    throw ConfigError(fmt::format("dryer channel: [{}] {}: {}", problem->section, problem->field, problem->message));
  const auto wall_start = std::chrono::steady_clock::now();
  const DryerChannel& c = t.channel;
  const double r = t.grain.member_radius_m;
  const double dt = dryer_timestep_s(t);
  const double height = c.height_m();
  Simulation sim(dt, 0.4 * r);
  sim.threads = 1;
  const ElasticMaterial grain = dryer_flow_particle(t);
  const PairProperties& pp = t.material.particle_particle;
  sim.particle_particle = mix_pair(grain, grain, {pp.restitution, t.particle_friction, pp.rolling_friction});
  add_dryer_walls(sim, t);
  sim.base.active = true;
  sim.base.z_m = 0;
  sim.base.facing = 1;
  sim.base.coefficients = sim.vertical_walls[0].coefficients;

  const MassProperties props = three_sphere_row_properties(r, t.grain.clump_aspect_ratio, t.material.particle.density_kg_m3);
  const double grain_volume = props.mass_kg / t.material.particle.density_kg_m3;
  const auto target = static_cast<std::size_t>(
      std::lround(t.flow.fill_solid_fraction * c.width_m * c.depth_m * height / grain_volume));
  place_grains(sim, t, target);

  DryerResult result;
  result.timestep_s = dt;
  result.grain_mass_kg = props.mass_kg;
  native::PvdSeries pvd;
  std::size_t frame = 0;
  auto write_frame = [&] {
    if (work_dir.empty()) return;
    const std::string name = fmt::format("particles_{:04d}.vtp", frame++);
    write_particles_vtp(work_dir / "vtk" / name, sim);
    pvd.add(sim.time_s(), name);
  };

  const auto settle_steps = static_cast<std::size_t>(std::ceil(t.flow.settle_s / dt));
  const auto warm_steps = static_cast<std::size_t>(std::ceil(t.flow.warm_up_s / dt));
  const auto sample_every = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(t.flow.sample_interval_s / dt)));
  const auto samples = static_cast<std::size_t>(std::lround(t.flow.measure_s / (static_cast<double>(sample_every) * dt)));
  const std::size_t total = settle_steps + warm_steps + samples * sample_every;
  std::size_t done = 0;
  double max_overlap = 0;
  const std::string label = fmt::format("dryer (wall friction {:g}, particle friction {:g})", t.grain_wall_friction,
                                        t.particle_friction);
  // The window's wall impulses, by the trapezoid rule of velocity Verlet's two half kicks:
  // their sum then balances the momentum change to rounding.
  bool measuring = false;
  double steel_impulse = 0, baffle_impulse = 0, smooth_impulse = 0;
  double steel_now = 0, baffle_now = 0, smooth_now = 0;
  auto read_loads = [&] {
    const WallLoads& l = sim.loads();
    steel_now = l.vertical_n[0].z;
    smooth_now = l.vertical_n[1].z + l.vertical_n[2].z + l.vertical_n[3].z;
    baffle_now = 0;
    for (const Vec3& f : l.strip_n) baffle_now += f.z;
  };
  auto advance = [&](std::size_t steps, const char* stage) {
    for (std::size_t k = 0; k < steps; ++k) {
      const double steel_before = steel_now, baffle_before = baffle_now, smooth_before = smooth_now;
      sim.step();
      if (measuring) {
        read_loads();
        steel_impulse += 0.5 * dt * (steel_before + steel_now);
        baffle_impulse += 0.5 * dt * (baffle_before + baffle_now);
        smooth_impulse += 0.5 * dt * (smooth_before + smooth_now);
      }
      max_overlap = std::max(max_overlap, sim.step_max_overlap_ratio());
      ++done;
      if (done % 2000 == 0) {
        const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        if (elapsed > t.numerics.wall_time_limit_s)
          throw std::runtime_error(fmt::format("{}: wall time limit of {} s reached at t = {:.3f} s", label,
                                               t.numerics.wall_time_limit_s, sim.time_s()));
        if (progress && done % 20000 == 0)
          progress(fmt::format("{}: {} t = {:.2f} s, step {}/{} ({:.0f} %), {:.0f} s left", label, stage, sim.time_s(),
                               done, total, 100.0 * static_cast<double>(done) / static_cast<double>(total),
                               elapsed * static_cast<double>(total - done) / static_cast<double>(done)));
      }
    }
  };

  sim.compute_forces();
  advance(settle_steps, "pour");
  // Keep the grains whose every member lies below the period's top; then the floor goes.
  std::vector<char> keep(sim.particles.size(), 1);
  for (std::size_t b = 0; b < sim.bodies.size(); ++b) {
    bool inside = true;
    for (std::uint32_t i = sim.bodies.first_member[b]; i < sim.bodies.first_member[b + 1]; ++i)
      inside = inside && sim.particles.z[i] + sim.particles.radius[i] <= height;
    if (!inside)
      for (std::uint32_t i = sim.bodies.first_member[b]; i < sim.bodies.first_member[b + 1]; ++i) keep[i] = 0;
  }
  sim.remove(keep);
  max_overlap = 0;  // the pour's impacts on the floor are not the flow's
  sim.base.active = false;
  sim.set_periodic_z(0, height);
  sim.compute_forces();
  result.grain_count = sim.bodies.size();
  if (result.grain_count == 0) throw std::runtime_error(label + ": no grain settled inside the period");
  write_frame();
  advance(warm_steps, "warm-up");
  write_frame();

  FlowRecordSettings fs;
  fs.period_m = height;
  fs.width_m = c.width_m;
  fs.depth_m = c.depth_m;
  fs.bin_size_m = t.flow.bin_size_m;
  fs.grain_mass_kg = props.mass_kg;
  fs.grain_volume_m3 = grain_volume;
  fs.dead_zone_interval_s = t.flow.dead_zone_interval_s;
  fs.dead_speed_fraction = t.flow.dead_speed_fraction;
  FlowRecord record(fs);
  const std::size_t n = sim.bodies.size();
  std::vector<Vec3> position(n), velocity(n);
  auto sample = [&] {
    const auto& images = sim.periodic_images();
    for (std::size_t b = 0; b < n; ++b) {
      position[b] = sim.bodies.position_m[b];
      position[b].z += static_cast<double>(images[b]) * height;
      velocity[b] = sim.bodies.velocity_m_s[b];
      const Vec3& p = sim.bodies.position_m[b];
      // Only a time step far too long lets a grain through a wall.
      if (!(p.x > -r && p.x < c.width_m + r && p.y > -r && p.y < c.depth_m + r))
        throw std::runtime_error(fmt::format("{}: a grain left the channel at t = {:.4f} s (x {:.4g}, y {:.4g} m)", label,
                                             sim.time_s(), p.x, p.y));
    }
    record.add(sim.time_s(), position, velocity);
  };
  auto momentum_z = [&] {
    double pz = 0;
    for (std::size_t b = 0; b < n; ++b) pz += sim.bodies.mass_kg[b] * sim.bodies.velocity_m_s[b].z;
    return pz;
  };
  sample();
  const double start_time = sim.time_s(), start_momentum = momentum_z();
  read_loads();
  measuring = true;
  const std::size_t frame_every = std::max<std::size_t>(1, samples / 10);
  for (std::size_t k = 1; k <= samples; ++k) {
    advance(sample_every, "flow");
    sample();
    if (k % frame_every == 0) write_frame();
  }
  record.summarise(result);
  result.window_s = sim.time_s() - start_time;
  result.momentum_change_z_kg_m_s = momentum_z() - start_momentum;
  result.weight_n = static_cast<double>(n) * props.mass_kg * -sim.gravity_z_m_s2;
  result.steel_wall_force_z_n = steel_impulse / result.window_s;
  result.baffle_force_z_n = baffle_impulse / result.window_s;
  result.smooth_wall_force_z_n = smooth_impulse / result.window_s;
  result.steps = done;
  result.max_overlap_ratio = max_overlap;
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();

  if (!work_dir.empty()) {
    pvd.write(work_dir / "vtk" / "particles.pvd");
    write_dryer_channel_vtk(t, result, work_dir / "vtk");
  }
  return result;
}

}  // namespace graincal::native
