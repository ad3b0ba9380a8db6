#include "core/version.hpp"
#include "native/oedometer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <fmt/format.h>

#include "core/contact_law.hpp"
#include "core/eepa.hpp"
#include "core/error.hpp"
#include "core/packing.hpp"
#include "native/fill_cache.hpp"
#include "native/rigid_bodies.hpp"
#include "native/simulation.hpp"
#include "native/vtk_output.hpp"

namespace graincal::native {

namespace {

constexpr double pi = std::numbers::pi;


// Solid volume fraction of the insertion column: random sequential insertion jams near 0.38
// in 3D, so a looser column keeps the number of rejected tries small.
constexpr double insertion_volume_fraction = 0.25;
// A settled random packing of spheres in a cylinder of 10-15 diameters is about 0.6 solid;
// 15 % more is inserted so that the levelling step has something to cut.
constexpr double fill_solid_fraction = 0.6 * 1.15;

// law: the EEPA law on every pair and wall, with the restitution and rolling friction converted
// at reference_overlap_m, or SJKR cohesion on every pair and wall, as the LIGGGHTS compression
// deck writes them (core/contact_law.hpp validated it).
void set_materials(Simulation& sim, const MaterialSet& m, const ContactLaw& law = {}, double reference_overlap_m = 0) {
  const auto pair = [&](const ElasticMaterial& other, const PairProperties& properties) {
    if (law.plasticity_ratio == 0) {
      PairCoefficients c = mix_pair(m.particle, other, properties);
      c.cohesion_energy_density_j_m3 = law.cohesion_energy_density_j_m3;
      return c;
    }
    const PairProperties converted = edinburgh_pair_properties(properties, reference_overlap_m);
    return with_eepa(mix_pair(m.particle, other, converted), law.plasticity_ratio, converted.restitution);
  };
  sim.particle_particle = pair(m.particle, m.particle_particle);
  const PairCoefficients wall = pair(m.wall, m.particle_wall);
  sim.base.coefficients = wall;
  sim.side.coefficients = wall;
  sim.piston.coefficients = wall;
  if (sim.bodies.empty()) sim.particles.set_density(m.particle.density_kg_m3);
  else set_body_density(sim.bodies, sim.particles, m.particle.density_kg_m3);
}

// Runs the whole test on one Simulation and fills the result.
class OedometerRun {
 public:
  OedometerRun(const Scenario& s, std::filesystem::path work_dir, const ProgressFn& on_progress,
               const KernelOptions& kernel)
      : s_(s),
        dir_(std::move(work_dir)),
        on_progress_(on_progress),
        // The fill steps with the fill material's time step, so that a shared fill does not
        // depend on the candidate G; compression switches to the material's (use_material).
        sim_(fill_timestep_s(s), kNativeSkinRadiusFraction * s.sizes.min_contact_radius_m()),
        start_(std::chrono::steady_clock::now()) {
    if (s.sizes.radius_m.empty() || s.sizes.radius_m.size() != s.sizes.mass_fraction.size())
      throw ConfigError("native oedometer: size distribution is empty or inconsistent");
    sim_.threads = kernel.threads;
    sim_.plain_pair_loop = kernel.plain_pair_loop;
    sim_.side = CylinderWall{true, 0.5 * s.apparatus.diameter_m, {}};
    sim_.base = PlaneWall{true, 0.0, 1.0, 0.0, {}};
    sim_.piston = PlaneWall{false, 0.0, -1.0, 0.0, {}};
    set_materials(sim_, s.fill_material);
    next_output_s_ = 0;
    result_.engine = "native";
    result_.engine_version = graincal_version();
    result_.timestep_s = sim_.dt_s;
    result_.rayleigh_time_s = sim_.dt_s / s.numerics.timestep_rayleigh_fraction;
  }

  // Clumps: the member spheres of one body share a body_id and follow each other.
  void load(const std::vector<Sphere>& packing) {
    const double density = s_.fill_material.particle.density_kg_m3;
    if (!s_.sizes.clumps()) {
      for (const Sphere& p : packing) sim_.particles.add({p.x_m, p.y_m, p.z_m}, p.radius_m, density);
    } else {
      // A dump lists atoms in LIGGGHTS' own (spatially sorted) order: gather each body first.
      std::vector<Sphere> sorted = packing;
      std::stable_sort(sorted.begin(), sorted.end(), [](const Sphere& a, const Sphere& b) { return a.body_id < b.body_id; });
      for (std::size_t first = 0, last = 0; first < sorted.size(); first = last) {
        std::vector<Vec3> members;
        for (last = first; last < sorted.size() && sorted[last].body_id == sorted[first].body_id; ++last) {
          members.push_back({sorted[last].x_m, sorted[last].y_m, sorted[last].z_m});
          if (sorted[last].radius_m != sorted[first].radius_m)
            throw ConfigError(fmt::format("native oedometer: the member spheres of clump {} differ in radius", sorted[first].body_id));
        }
        if (sorted[first].body_id <= 0)
          throw ConfigError("native oedometer: a clump packing's spheres need their body (LIGGGHTS mol) ids");
        add_three_sphere_row(sim_.bodies, sim_.particles, members, sorted[first].radius_m, density);
      }
    }
    sim_.compute_forces();
  }
  // The freshly inserted column is released falling at the pour's speed.
  void release(double speed_m_s) {
    for (std::size_t i = 0; i < sim_.particles.size(); ++i) sim_.particles.vz[i] = -speed_m_s;
    for (Vec3& v : sim_.bodies.velocity_m_s) v = {0, 0, -speed_m_s};
  }

  // Settles under gravity for at least min_time_s and at most max_time_s; stops earlier once
  // the kinetic energy per particle is below the settings' threshold.
  void settle(double min_time_s, double max_time_s) {
    const double t_end = sim_.time_s() + max_time_s, t_min = sim_.time_s() + min_time_s;
    const double threshold = s_.numerics.fill.kinetic_energy_settled_j_per_particle;
    while (sim_.time_s() < t_end) {
      advance(Stage::fill);
      if (sim_.time_s() > t_min && steps_ % 100 == 0 &&
          sim_.translational_kinetic_energy_j() < threshold * static_cast<double>(grain_count()))
        break;
    }
  }

  // Switches to the scenario's material and runs exactly `time_s` (no early stop).
  void use_material() {
    set_materials(sim_, s_.material, compression_law(s_), kEepaReferenceOverlapRatio * s_.sizes.mean_radius_m());
    sim_.dt_s = timestep_s(s_);
    result_.timestep_s = sim_.dt_s;
    result_.rayleigh_time_s = sim_.dt_s / s_.numerics.timestep_rayleigh_fraction;
  }

  void settle_with_material(double time_s) {
    use_material();
    sim_.compute_forces();
    const double t_end = sim_.time_s() + time_s;
    while (sim_.time_s() < t_end - 0.5 * sim_.dt_s) advance(Stage::fill);
  }

  // Deletes the particles whose centre is above the fill height. Clumps fill by mass only
  // (levelling would cut bodies apart), as the LIGGGHTS clump deck does: nothing is cut.
  void level() {
    if (!sim_.bodies.empty()) return;
    std::vector<char> keep(sim_.particles.size());
    for (std::size_t i = 0; i < keep.size(); ++i)
      keep[i] = sim_.particles.z[i] <= s_.apparatus.fill_height_m;
    sim_.remove(keep);
    sim_.compute_forces();
  }

  void record_fill() {
    const Particles& p = sim_.particles;
    double solid = 0, mass = 0;
    const RigidBodies& bodies = sim_.bodies;
    if (bodies.empty())
      for (std::size_t i = 0; i < p.size(); ++i) solid += sphere_volume_m3(p.radius[i]);
    for (std::size_t b = 0; b < bodies.size(); ++b) solid += bodies.mass_kg[b] / bodies.density_kg_m3[b];
    use_material();
    if (bodies.empty())
      for (std::size_t i = 0; i < p.size(); ++i) mass += p.mass[i];
    for (double m : bodies.mass_kg) mass += m;
    const double rc = sim_.side.radius_m;
    // As the LIGGGHTS engine reads it: the nominal height of a levelled bed, the mean surface of
    // a bed filled by mass.
    const auto surface_m = [&] {
      Packing bed;
      for (std::size_t i = 0; i < p.size(); ++i) bed.spheres.push_back({p.x[i], p.y[i], p.z[i], p.radius[i], p.mass[i] / sphere_volume_m3(p.radius[i])});
      return bed.surface_m(rc);
    };
    // A clump bed's height is its top grain's, as the LIGGGHTS clump deck reports it
    // (GRAINCAL_BED_TOP), and its count is of grains (bodies), as there.
    result_.bed_height_after_fill_m = !bodies.empty()       ? sim_.bed_top_m()
                                      : s_.sample_mass_kg > 0 ? surface_m()
                                                              : s_.apparatus.fill_height_m;
    result_.fill_porosity = 1.0 - solid / (pi * rc * rc * result_.bed_height_after_fill_m);
    result_.particle_count = grain_count();
    result_.particle_mass_kg = mass;
    weight_n_ = mass * -sim_.gravity_z_m_s2;
    frame();
  }

  // piston_start_m < 0: just above the highest particle, 5 % of the smallest radius.
  void compress(double piston_start_m = -1) {
    sim_.compute_forces();  // forces with the compression material
    const Protocol& pr = s_.protocol;
    const double approach_speed = pr.preload_speed_m_s * s_.numerics.preload_speedup;
    sim_.piston.active = true;
    sim_.piston.z_m = piston_start_m >= 0 ? piston_start_m : sim_.bed_top_m() + 0.05 * s_.sizes.min_radius_m();
    sim_.piston.velocity_z_m_s = -approach_speed * std::max(1.0, s_.numerics.approach_speedup);
    double peak = 0;
    move_piston(Stage::approach, [](double f) { return f > 0; });
    sim_.piston.velocity_z_m_s = -approach_speed;
    move_piston(Stage::preload, [&](double f) { return f >= pr.preload_force_n; });
    frame();
    sim_.piston.velocity_z_m_s = -pr.loading_speed_m_s * s_.numerics.piston_speedup;
    move_piston(Stage::loading, [&](double f) { return f >= pr.target_force_n; });
    peak = piston_force();
    result_.mean_overlap_ratio = sim_.mean_overlap_ratio();
    frame();
    sim_.piston.velocity_z_m_s = pr.unloading_speed_m_s * s_.numerics.piston_speedup;
    move_piston(Stage::unloading, [&](double f) { return f <= pr.end_force_n; });
    frame();
    (void)peak;
  }

  SimulationResult finish() {
    result_.steps = static_cast<double>(steps_);
    result_.wall_time_s = elapsed_s();
    if (!dir_.empty()) pvd_.write(dir_ / "vtk" / "particles.pvd");
    report(Stage::unloading, true);
    return std::move(result_);
  }

  Simulation& sim() { return sim_; }
  // Grains: spheres, or the bodies of clumps (whose kinetic energy the settling check reads).
  std::size_t grain_count() const { return sim_.bodies.empty() ? sim_.particles.size() : sim_.bodies.size(); }

  FillState fill_state() const { return {sim_, result_, next_output_s_, steps_, particle_steps_}; }
  void start_from(const FillState& fill) {
    const int threads = sim_.threads;
    const bool plain = sim_.plain_pair_loop;
    sim_ = fill.sim;
    sim_.threads = threads;  // the kernel options of this run (the same bits for any)
    sim_.plain_pair_loop = plain;
    result_ = fill.result;
    next_output_s_ = fill.next_output_s;
    steps_ = fill.steps;
    particle_steps_ = fill.particle_steps;
  }

 private:
  double piston_force() const { return -sim_.loads().piston_n.z; }

  template <class Done>
  void move_piston(Stage stage, Done done) {
    while (!done(piston_force())) {
      advance(stage);
      if (sim_.piston.z_m <= sim_.base.z_m)
        throw std::runtime_error("native oedometer: the piston reached the base");
      if (stage == Stage::unloading && sim_.piston.z_m > s_.apparatus.height_m + 1.0)
        throw std::runtime_error("native oedometer: unloading never fell to the end force");
    }
    output_row(stage);  // the state that ended the stage (the peak, for loading)
  }

  void advance(Stage stage) {
    sim_.step();
    ++steps_;
    particle_steps_ += static_cast<double>(sim_.particles.size());
    if (stage != Stage::fill)
      result_.max_overlap_ratio = std::max(result_.max_overlap_ratio, sim_.step_max_overlap_ratio());
    if (sim_.time_s() >= next_output_s_) {
      next_output_s_ += s_.numerics.output_interval_s;
      output_row(stage);
    }
  }

  void output_row(Stage stage) {
    TimeSeries& ts = result_.series;
    const WallLoads& w = sim_.loads();
    const double ke = sim_.translational_kinetic_energy_j();
    if (!std::isfinite(ke)) throw std::runtime_error("native oedometer: kinetic energy is not finite");
    ts.time_s.push_back(sim_.time_s());
    ts.stage.push_back(static_cast<int>(stage));
    ts.piston_z_m.push_back(sim_.piston.active ? sim_.piston.z_m : s_.apparatus.height_m);
    ts.piston_force_n.push_back(piston_force());
    ts.base_force_n.push_back(w.base_n.z);
    ts.wall_vertical_force_n.push_back(w.side_n.z);
    ts.wall_radial_force_n.push_back(w.side_radial_n);
    ts.kinetic_energy_j.push_back(ke);
    ts.bed_height_m.push_back(sim_.bed_top_m());
    if (ts.size() % 200 == 0) report(stage, false);
    if (elapsed_s() > s_.numerics.wall_time_limit_s)
      throw std::runtime_error(fmt::format("native oedometer: wall time limit {} s exceeded",
                                           s_.numerics.wall_time_limit_s));
  }

  void report(Stage stage, bool) {
    if (!on_progress_) return;
    on_progress_(Progress{stage, sim_.time_s(), static_cast<double>(steps_), particle_steps_,
                          elapsed_s(), piston_force(), sim_.particles.size()});
  }

  void frame() {
    if (dir_.empty()) return;
    const std::string name = fmt::format("particles_{:04d}.vtp", frames_);
    write_particles_vtp(dir_ / "vtk" / name, sim_);
    write_geometry_vtp(dir_ / "vtk" / fmt::format("geometry_{:04d}.vtp", frames_), sim_,
                       s_.apparatus.height_m);
    pvd_.add(sim_.time_s(), name);
    ++frames_;
  }

  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

  const Scenario& s_;
  std::filesystem::path dir_;
  const ProgressFn& on_progress_;
  Simulation sim_;
  std::chrono::steady_clock::time_point start_;
  SimulationResult result_;
  PvdSeries pvd_;
  double next_output_s_ = 0;
  long steps_ = 0;
  double particle_steps_ = 0;
  double weight_n_ = 0;
  int frames_ = 0;
};

}  // namespace

namespace {


// Clumps as the LIGGGHTS clump deck pours them: by mass only, each body a row of three member
// spheres of its class's volume, randomly oriented, in a column looser by the aspect ratio
// (deck_writer.cpp: insertion fraction 0.30 / alpha), no member overlapping another.
std::vector<Sphere> insert_random_clumps(const Scenario& s) {
  const SizeDistribution& sd = s.sizes;
  if (s.sample_mass_kg <= 0)
    throw ConfigError("native oedometer: clumps fill by mass only (sample_mass_kg): a levelled bed would cut them apart");
  const double rc = 0.5 * s.apparatus.diameter_m, alpha = sd.clump_aspect_ratio, member = sd.member_radius_factor();
  std::mt19937 rng(s.packing_seed);
  std::discrete_distribution<std::size_t> pick = size_class_picker(sd);
  std::vector<double> radii;  // of the members
  double solid = 0;
  while (solid < s.sample_mass_kg / s.fill_material.particle.density_kg_m3) {
    const double r_equivalent = sd.radius_m[pick(rng)];
    radii.push_back(member * r_equivalent);
    solid += sphere_volume_m3(r_equivalent);
  }
  const double bound_max = alpha * member * sd.max_radius_m();
  const double reach_area = pi * (rc - bound_max) * (rc - bound_max);
  const double top = std::max({s.numerics.fill.insertion_height_m, s.apparatus.height_m,
                               solid / (insertion_volume_fraction / alpha * reach_area) + 2 * bound_max});
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Sphere> out;
  for (std::size_t b = 0; b < radii.size(); ++b) {
    const double r = radii[b], bound = alpha * r, c = (alpha - 1) * r;
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000) throw std::runtime_error("native fill: cannot place a clump");
      const double rho = (rc - bound) * std::sqrt(unit(rng)), phi = 2 * pi * unit(rng);
      const Vec3 centre{rho * std::cos(phi), rho * std::sin(phi), bound + (top - 2 * bound) * unit(rng)};
      const Orientation q = random_orientation(unit(rng), unit(rng), unit(rng));
      // The body z axis in the world: the third column of the rotation matrix.
      const Vec3 axis{2 * (q.x * q.z + q.w * q.y), 2 * (q.y * q.z - q.w * q.x), 1 - 2 * (q.x * q.x + q.y * q.y)};
      const std::array<Vec3, 3> members{centre - c * axis, centre, centre + c * axis};
      bool free = true;
      for (std::size_t o = 0; o < out.size() && free; ++o)
        for (const Vec3& m : members) {
          const double dx = m.x - out[o].x_m, dy = m.y - out[o].y_m, dz = m.z - out[o].z_m, rs = r + out[o].radius_m;
          if (dx * dx + dy * dy + dz * dz < rs * rs) {
            free = false;
            break;
          }
        }
      if (free) {
        for (const Vec3& m : members)
          out.push_back({m.x, m.y, m.z, r, static_cast<long>(b + 1)});
        break;
      }
    }
  }
  return out;
}

}  // namespace

std::discrete_distribution<std::size_t> size_class_picker(const SizeDistribution& sd) {
  std::vector<double> weights;
  for (std::size_t k = 0; k < sd.radius_m.size(); ++k) weights.push_back(sd.mass_fraction[k] / std::pow(sd.radius_m[k], 3));
  return std::discrete_distribution<std::size_t>(weights.begin(), weights.end());
}

std::vector<Sphere> insert_random_packing(const Scenario& s) {
  if (s.sizes.clumps()) return insert_random_clumps(s);
  const SizeDistribution& sd = s.sizes;
  const double rc = 0.5 * s.apparatus.diameter_m;
  const double area = pi * rc * rc;
  std::mt19937 rng(s.packing_seed);
  std::discrete_distribution<std::size_t> pick = size_class_picker(sd);
  std::vector<double> radii;
  double solid = 0;
  const double density = s.fill_material.particle.density_kg_m3;
  const double target_solid = s.sample_mass_kg > 0 ? s.sample_mass_kg / density
                                                   : fill_solid_fraction * area * s.apparatus.fill_height_m;
  while (solid < target_solid) {
    radii.push_back(sd.radius_m[pick(rng)]);
    solid += sphere_volume_m3(radii.back());
  }
  // The column is sized by the region the centres can reach (radius rc - r_max, from r_max
  // up): in a narrow cylinder (the CI-scale 40 mm one with r = 4.5 mm) the full cross-section
  // overstates it by (rc / (rc - r_max))^2 = 1.7 and insertion jammed.
  const double r_max = sd.max_radius_m();
  const double reach_area = pi * (rc - r_max) * (rc - r_max);
  const double top = std::max({s.numerics.fill.insertion_height_m, s.apparatus.height_m,
                               solid / (insertion_volume_fraction * reach_area) + 2 * r_max});
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Sphere> out;
  out.reserve(radii.size());
  for (double r : radii) {
    for (int attempt = 0;; ++attempt) {
      if (attempt > 100000) throw std::runtime_error("native fill: cannot place a particle");
      // Uniform in the disk of radius rc - r and in z between r and top - r.
      const double rho = (rc - r) * std::sqrt(unit(rng)), phi = 2 * pi * unit(rng);
      const Sphere c{rho * std::cos(phi), rho * std::sin(phi), r + (top - 2 * r) * unit(rng), r};
      bool free = true;
      for (const Sphere& o : out) {
        const double dx = c.x_m - o.x_m, dy = c.y_m - o.y_m, dz = c.z_m - o.z_m;
        const double rs = r + o.radius_m;
        if (dx * dx + dy * dy + dz * dz < rs * rs) {
          free = false;
          break;
        }
      }
      if (free) {
        out.push_back(c);
        break;
      }
    }
  }
  return out;
}

SimulationResult run_oedometer(const Scenario& s, const std::filesystem::path& work_dir,
                               const ProgressFn& on_progress, const KernelOptions& kernel, FillCache* fills) {
  OedometerRun run(s, work_dir, on_progress, kernel);
  const auto fill = [&] {
    run.load(insert_random_packing(s));
    const FillSettings& settings = s.numerics.fill;
    run.release(release_speed_m_s(settings));
    // The whole column is inserted at once; it falls during insertion_time and settles after.
    run.settle(settings.insertion_time_s, settings.insertion_time_s + settings.settle_time_s);
    run.level();
    run.settle(0.1 * settings.settle_time_s, settings.settle_time_s);
    return run.fill_state();
  };
  if (fills) run.start_from(*fills->get(fill_key(s), fill));
  else fill();
  run.record_fill();
  run.compress();
  return run.finish();
}

SimulationResult run_oedometer_from_packing(const Scenario& s, const std::vector<Sphere>& packing,
                                            const std::filesystem::path& work_dir,
                                            const ProgressFn& on_progress, PackingSettle settle,
                                            const KernelOptions& kernel) {
  OedometerRun run(s, work_dir, on_progress, kernel);
  run.load(packing);
  double piston_start_m = -1;
  if (settle == PackingSettle::like_liggghts_deck) {
    // As write_compression_deck (write_clump_deck) places it: half the smallest (member)
    // radius above the packing's top grain as read, before the re-settle.
    piston_start_m = run.sim().bed_top_m() + 0.5 * s.sizes.min_contact_radius_m();
    run.settle_with_material(kCompressionSettleTime_s);
  } else {
    run.settle(0.1 * s.numerics.fill.settle_time_s, s.numerics.fill.settle_time_s);
  }
  run.record_fill();
  run.compress(piston_start_m);
  return run.finish();
}

}  // namespace graincal::native
