#include "io/config.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <toml++/toml.h>

#include "core/observable_registry.hpp"
#include "core/error.hpp"
#include "io/instron.hpp"
#include "io/rev_job.hpp"
#include "io/micromacro_job.hpp"
#include "io/dryer_job.hpp"
#include "io/toml_section.hpp"
#include "io/units.hpp"
#include "core/executor.hpp"
#include "core/wall_pressure.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

// The fields each section accepts. Section::only() checks a table against these lists and
// config_sections() exposes the same lists (docs/job-reference.md documents every field;
// tests/unit/test_job_reference.cpp checks it does), so the two cannot diverge.
using Keys = std::vector<std::string>;
const Keys kJobKeys = {"name", "engine", "mpi_ranks", "parallel_runs", "run_dir", "material", "apparatus", "protocol",
                       "particles", "numerics", "test", "free", "objective", "optimizer", "sensitivity",
                       "diagnosis", "executor"};
const Keys kScenarioKeys = {"material", "apparatus", "protocol", "particles", "numerics", "packing_seed", "sample_mass_kg"};
const Keys kApparatusKeys = {"type", "diameter_m", "height_m", "fill_height_m", "blank_test", "width_m", "thickness_m",
                             "wall_floor_gap_m", "pour_width_fraction"};
const Keys kChamberOnlyKeys = {"width_m", "thickness_m", "wall_floor_gap_m", "pour_width_fraction"};
const Keys kProtocolKeys = {"preload_force_n", "preload_speed_m_s", "target_force_n", "loading_speed_m_s",
                            "unloading_speed_m_s", "end_force_n"};
const Keys kParticlesKeys = {"distribution", "radius_m", "mass_fraction", "min_radius_m", "max_radius_m", "classes",
                             "clump_aspect_ratio"};
const Keys kNumericsKeys = {"timestep_rayleigh_fraction", "packing_seeds", "perturbation_replicates", "piston_speedup",
                            "preload_speedup", "approach_speedup", "output_interval_s", "wall_time_limit_s", "vtk_output", "vtk_interval_s",
                            "fill"};
const Keys kFillKeys = {"insertion_height_m", "insertion_time_s", "settle_time_s", "kinetic_energy_settled_j_per_particle",
                        "fill_with_reference_material", "pour_drop_height_m"};
const Keys kTestKeys = {"name", "measurement", "blank_test", "diameter_m", "fill_height_m", "sample_mass_kg", "target_force_n",
                        "lateral_pressure_ratio", "base_to_piston_ratio", "weighed_mass_kg", "apparatus"};
const Keys kFreeKeys = {"name", "targets", "lower", "upper", "start", "scale"};
const Keys kObjectiveKeys = {"grid_points", "loading_weight", "unloading_weight", "loading_start_fraction",
                             "lateral_pressure_ratio_weight", "base_to_piston_ratio_weight"};
const Keys kOptimizerKeys = {"algorithm", "max_evaluations", "relative_x_tolerance", "relative_f_tolerance",
                             "initial_step", "random_seed", "jacobian_step"};
const Keys kDiagnosisKeys = {"evaluations", "baseline_evaluations", "noise_replicates", "algorithm", "variant_tests",
                             "selfcheck"};
const Keys kExecutorKeys = {"kind", "retries", "max_queued", "partition", "account", "time_limit_s", "tasks_per_run",
                            "cpus_per_task", "extra_args", "poll_interval_s"};
const Keys kSelfCheckKeys = {"effects", "include_null", "withheld", "lab_packing_seed", "measure_wall_forces", "start_from_fit",
                             "blank_test", "planted"};
const Keys kMaterialKeys = {"name", "source", "particle", "wall", "particle_particle", "particle_wall"};
const Keys kElasticKeys = {"name", "shear_modulus_pa", "poisson_ratio", "density_kg_m3"};
const Keys kPairKeys = {"restitution", "static_friction", "rolling_friction"};

// [sensitivity]: the fields of each method; a field of another method is an error.
const std::map<std::string, std::set<std::string>> kSensitivityFieldsOfMethod = {
    {"oat", {"center", "step"}},
    {"morris", {"trajectories", "levels", "seed"}},
    {"sobol", {"base_samples", "bootstrap", "seed"}},
    {"grid", {"axes", "points"}},
    {"profile", {"center", "profile_points", "reoptimize", "reoptimize_evaluations"}},
};
// "method", "observables" and every method's fields, in sorted order.
const Keys kSensitivityKeys = [] {
  std::set<std::string> all{"method", "observables"};
  for (const auto& [method, fields] : kSensitivityFieldsOfMethod) all.insert(fields.begin(), fields.end());
  return Keys(all.begin(), all.end());
}();


ElasticMaterial read_elastic(const Section& s) {
  s.only(kElasticKeys);
  ElasticMaterial m;
  m.name = s.text("name", "");
  m.shear_modulus_pa = s.positive("shear_modulus_pa");
  m.poisson_ratio = s.in_range("poisson_ratio", 0.0, 0.5);
  m.density_kg_m3 = s.positive("density_kg_m3");
  return m;
}

PairProperties read_pair(const Section& s) {
  s.only(kPairKeys);
  PairProperties p;
  // c_r = 0 makes beta undefined (ln 0); 1 is the elastic limit LIGGGHTS accepts.
  p.restitution = s.in_range("restitution", 1e-3, 1.0);
  p.static_friction = s.in_range("static_friction", 0.0, 10.0);
  p.rolling_friction = s.in_range("rolling_friction", 0.0, 10.0, 0.0);
  return p;
}

MaterialSet read_material(const Section& s) {
  s.only(kMaterialKeys);
  MaterialSet m;
  m.name = s.text("name");
  m.source = s.text("source");
  m.particle = read_elastic(s.required_sub("particle"));
  m.wall = read_elastic(s.required_sub("wall"));
  m.particle_particle = read_pair(s.required_sub("particle_particle"));
  m.particle_wall = read_pair(s.required_sub("particle_wall"));
  return m;
}

Oedometer read_apparatus(const Section& s) {
  s.only(kApparatusKeys);
  const std::string type = s.text("type", "cylinder_oedometer");
  Oedometer o;
  if (type == "cuboid_chamber") {
    // The pea REV study's box with its lid (core/scenario.hpp CuboidChamber).
    if (s.has("diameter_m")) s.error_at(nullptr, "diameter_m", "a cuboid_chamber has width_m and thickness_m, not a diameter");
    o.type = ApparatusType::cuboid_chamber;
    CuboidChamber& c = o.chamber;
    c.width_m = s.positive("width_m");
    c.thickness_m = s.positive("thickness_m");
    c.wall_floor_gap_m = s.number("wall_floor_gap_m", c.wall_floor_gap_m);
    if (c.wall_floor_gap_m < 0) s.error_at(nullptr, "wall_floor_gap_m", "must be >= 0");
    c.pour_width_fraction = s.in_range("pour_width_fraction", 0.05, 1.0, c.pour_width_fraction);
  } else if (type == "cylinder_oedometer") {
    for (const std::string& key : kChamberOnlyKeys)
      if (s.has(key)) s.error_at(nullptr, key, "belongs to a cuboid_chamber; a cylinder_oedometer has diameter_m");
    o.diameter_m = s.positive("diameter_m");
  } else {
    s.error_at(nullptr, "type", fmt::format("'{}' is not 'cylinder_oedometer' or 'cuboid_chamber'", type));
  }
  o.height_m = s.positive("height_m");
  o.fill_height_m = s.positive("fill_height_m");
  if (o.fill_height_m > o.height_m)
    s.error_at(nullptr, "fill_height_m",
               fmt::format("{} m exceeds the {} height {} m", o.fill_height_m, o.is_chamber() ? "chamber" : "cylinder", o.height_m));
  o.chamber.height_m = o.height_m;
  o.chamber.fill_height_m = o.fill_height_m;
  return o;
}

Protocol read_protocol(const Section& s) {
  s.only(kProtocolKeys);
  Protocol p;
  p.preload_force_n = s.positive("preload_force_n");
  p.preload_speed_m_s = s.positive("preload_speed_m_s");
  p.target_force_n = s.positive("target_force_n");
  p.loading_speed_m_s = s.positive("loading_speed_m_s");
  p.unloading_speed_m_s = s.positive("unloading_speed_m_s", p.loading_speed_m_s);
  p.end_force_n = s.positive("end_force_n");
  if (p.target_force_n <= p.preload_force_n)
    s.error_at(nullptr, "target_force_n", "must exceed preload_force_n");
  if (p.end_force_n >= p.target_force_n) s.error_at(nullptr, "end_force_n", "must be below target_force_n");
  return p;
}

SizeDistribution read_particles(const Section& s) {
  s.only(kParticlesKeys);
  SizeDistribution d;
  // 3-sphere clumps (see SizeDistribution); at 3 and above the outer spheres part.
  d.clump_aspect_ratio = s.in_range("clump_aspect_ratio", 1.0, 2.9, 1.0);
  const std::string kind = s.text("distribution");
  if (kind == "discrete") {
    d.radius_m = s.numbers("radius_m");
    d.mass_fraction = s.numbers("mass_fraction");
    if (d.radius_m.size() != d.mass_fraction.size())
      s.error_at(nullptr, "mass_fraction", "needs one entry per radius");
  } else if (kind == "uniform") {
    // Uniform in radius by number, discretised into equal-width classes; the mass fraction
    // of a class is proportional to r^3 at its centre.
    const double lo = s.positive("min_radius_m"), hi = s.positive("max_radius_m");
    if (hi < lo) s.error_at(nullptr, "max_radius_m", "must be >= min_radius_m");
    const int classes = static_cast<int>(s.in_range("classes", 1, 20, 5));
    for (int k = 0; k < classes; ++k) {
      const double r = classes == 1 ? lo : lo + (hi - lo) * (k + 0.5) / classes;
      d.radius_m.push_back(r);
      d.mass_fraction.push_back(r * r * r);
    }
  } else {
    s.error_at(nullptr, "distribution", fmt::format("'{}' is not 'discrete' or 'uniform'", kind));
  }
  double total = 0;
  for (std::size_t k = 0; k < d.radius_m.size(); ++k) {
    if (!(d.radius_m[k] > 0)) s.error_at(nullptr, "radius_m", "radii must be > 0");
    if (d.mass_fraction[k] < 0) s.error_at(nullptr, "mass_fraction", "fractions must be >= 0");
    total += d.mass_fraction[k];
  }
  if (!(total > 0)) s.error_at(nullptr, "mass_fraction", "fractions must not all be zero");
  for (auto& f : d.mass_fraction) f /= total;
  return d;
}

Numerics read_numerics(const Section& s, std::vector<std::uint32_t>* seeds) {
  s.only(kNumericsKeys);
  Numerics n;
  n.timestep_rayleigh_fraction = s.in_range("timestep_rayleigh_fraction", 0.01, 0.5, 0.25);
  n.piston_speedup = s.positive("piston_speedup", n.piston_speedup);
  n.preload_speedup = s.positive("preload_speedup", n.preload_speedup);
  if (s.has("approach_speedup")) n.approach_speedup = s.in_range("approach_speedup", 1.0, 1e4);
  n.output_interval_s = s.positive("output_interval_s", n.output_interval_s);
  n.wall_time_limit_s = s.positive("wall_time_limit_s", n.wall_time_limit_s);
  n.perturbation_replicates = static_cast<int>(s.in_range("perturbation_replicates", 1, 32, 1));
  n.vtk_output = s.boolean("vtk_output", n.vtk_output);
  n.vtk_interval_s = s.positive("vtk_interval_s", n.vtk_interval_s);
  if (seeds && s.has("packing_seeds")) {
    seeds->clear();
    for (double v : s.numbers("packing_seeds")) {
      if (v < 1 || v != std::floor(v) || v > 1e6) s.error_at(nullptr, "packing_seeds", "seeds are integers 1..1000000");
      seeds->push_back(static_cast<std::uint32_t>(v));
    }
  }
  if (auto f = s.sub("fill")) {
    f->only(kFillKeys);
    n.fill.insertion_height_m = f->number("insertion_height_m", 0.0);
    n.fill.insertion_time_s = f->positive("insertion_time_s", n.fill.insertion_time_s);
    n.fill.settle_time_s = f->positive("settle_time_s", n.fill.settle_time_s);
    n.fill.kinetic_energy_settled_j_per_particle =
        f->positive("kinetic_energy_settled_j_per_particle", n.fill.kinetic_energy_settled_j_per_particle);
    n.fill.fill_with_reference_material = f->boolean("fill_with_reference_material", true);
    n.fill.pour_drop_height_m = f->in_range("pour_drop_height_m", 0.0, 5.0, 0.0);
  }
  return n;
}

fs::path resolve(const fs::path& base_file, const std::string& relative) {
  const fs::path p(relative);
  return p.is_absolute() ? p : base_file.parent_path() / p;
}

// The grains must leave room across the bed; a chamber takes spheres filled to its height.
void check_grains_fit(const Section& at, const Scenario& s) {
  if (2 * s.sizes.max_radius_m() * 4 > s.apparatus.narrowest_width_m())
    at.error_at(nullptr, "particles",
                s.apparatus.is_chamber() ? "the largest grain is wider than a quarter of the chamber's thickness"
                                         : "the largest grain is wider than a quarter of the cylinder diameter");
  if (s.apparatus.is_chamber() && s.sizes.clumps())
    at.error_at(nullptr, "particles", "a cuboid_chamber test takes spheres (no clump_aspect_ratio)");
}

// The shared scenario sections of a job or scenario file.
Scenario read_scenario(const Section& root, const fs::path& path, std::vector<std::uint32_t>* seeds) {
  Scenario s;
  s.material = load_material_file(resolve(path, root.text("material")));
  s.fill_material = s.material;
  s.apparatus = read_apparatus(root.required_sub("apparatus"));
  s.protocol = read_protocol(root.required_sub("protocol"));
  s.sizes = read_particles(root.required_sub("particles"));
  if (auto n = root.sub("numerics")) s.numerics = read_numerics(*n, seeds);
  check_grains_fit(root, s);
  return s;
}

Scale read_scale(const Section& s) {
  const std::string scale = s.text("scale", "linear");
  if (scale == "linear") return Scale::linear;
  if (scale == "log") return Scale::log;
  s.error_at(nullptr, "scale", fmt::format("'{}' is not 'linear' or 'log'", scale));
}

// Default targets for the parameter names users write most.
std::vector<std::string> default_targets(const std::string& name) {
  if (name == "shear_modulus_pa") return {"particle.shear_modulus_pa"};
  if (name == "static_friction") return {"particle_particle.static_friction"};
  if (name == "restitution") return {"particle_particle.restitution"};
  if (name == "rolling_friction") return {"particle_particle.rolling_friction"};
  if (name == "wall_static_friction") return {"particle_wall.static_friction"};
  return {name};
}

// A list of physical parameter vectors, one value per [[free]] parameter within its bounds.
std::vector<double> read_point(const Section& s, const std::string& key, const toml::node& node,
                               const std::vector<FreeParameter>& free) {
  const toml::array* row = node.as_array();
  if (!row || row->size() != free.size())
    s.error_at(&node, key, fmt::format("expected one number per [[free]] parameter ({})", free.size()));
  std::vector<double> point;
  for (std::size_t i = 0; i < free.size(); ++i) {
    const toml::node& item = (*row)[i];
    double v = 0;
    if (const auto* text = item.as_string()) {
      // A quantity in the unit of what the parameter sets ("11 MPa" for a shear modulus).
      const std::string unit = target_unit(free[i].targets.front());
      const auto quantity = parse_quantity(text->get(), unit);
      if (unit == "1") s.error_at(&item, key, fmt::format("{} has no unit, so no unit string", free[i].name));
      if (!quantity) s.error_at(&item, key, quantity.error());
      v = *quantity;
    } else {
      const auto number = item.value<double>();
      if (!number || !std::isfinite(*number)) s.error_at(&item, key, "expected a number in the array");
      v = *number;
    }
    if (v < free[i].lower || v > free[i].upper)
      s.error_at(&item, key, fmt::format("{} = {} lies outside [{}, {}]", free[i].name, v, free[i].lower, free[i].upper));
    point.push_back(v);
  }
  return point;
}

SensitivitySettings read_sensitivity(const Section& s, const std::vector<FreeParameter>& free) {
  s.only(kSensitivityKeys);
  SensitivitySettings o;
  o.method = s.text("method");
  const auto method = kSensitivityFieldsOfMethod.find(o.method);
  if (method == kSensitivityFieldsOfMethod.end())
    s.error_at(s.node_of("method"), "method", fmt::format("'{}' is not one of oat, morris, sobol, grid, profile", o.method));
  // A field of another method is a mistake (it would be ignored), not a default.
  for (const auto& key : kSensitivityKeys)
    if (s.has(key) && key != "method" && key != "observables" && !method->second.count(key))
      s.error_at(s.node_of(key), key, fmt::format("does not apply to method '{}'", o.method));

  if (s.has("observables")) {
    o.observables = s.texts("observables");
    if (o.observables.empty()) s.error_at(s.node_of("observables"), "observables", "must not be empty");
    std::vector<std::string> known;
    for (const auto& info : sensitivity_observables()) known.push_back(info.name);
    for (const auto& name : o.observables)
      if (std::find(known.begin(), known.end(), name) == known.end())
        s.error_at(s.node_of("observables"), "observables",
                   fmt::format("unknown observable '{}' (known: {})", name, fmt::join(known, ", ")));
  }
  o.seed = static_cast<std::uint64_t>(s.integer("seed", 0, 1000000000, 1));
  if (s.has("center")) {
    o.center = read_point(s, "center", *s.node_of("center"), free);
  }
  o.step_unit = s.in_range("step", 1e-4, 0.5, 0.1);
  o.trajectories = static_cast<std::size_t>(s.integer("trajectories", 2, 10000, 4));
  o.levels = static_cast<std::size_t>(s.integer("levels", 2, 100, 4));
  if (o.levels % 2 != 0)
    s.error_at(s.node_of("levels"), "levels", fmt::format("must be even (Morris 1991), got {}", o.levels));
  o.base_samples = static_cast<std::size_t>(s.integer("base_samples", 2, 1 << 20, 16));
  if ((o.base_samples & (o.base_samples - 1)) != 0)
    s.error_at(s.node_of("base_samples"), "base_samples",
               fmt::format("must be a power of two (keeps the Sobol sequence balanced), got {}", o.base_samples));
  o.bootstrap = static_cast<std::size_t>(s.integer("bootstrap", 0, 100000, 200));
  if (o.method == "grid") {
    if (s.has("axes") == s.has("points")) s.error_at(nullptr, "axes", "give either axes or points");
    if (s.has("axes")) {
      const toml::array* axes = s.node_of("axes")->as_array();
      if (!axes || axes->size() != free.size())
        s.error_at(s.node_of("axes"), "axes", fmt::format("expected one level count per [[free]] parameter ({})", free.size()));
      for (const auto& item : *axes) {
        const auto v = item.value<std::int64_t>();
        if (!item.is_integer() || !v || *v < 1 || *v > 1000)
          s.error_at(&item, "axes", "level counts are integers 1..1000");
        o.axes.push_back(static_cast<std::size_t>(*v));
      }
    } else {
      const toml::array* points = s.node_of("points")->as_array();
      if (!points || points->empty()) s.error_at(s.node_of("points"), "points", "expected an array of points");
      for (const auto& row : *points) o.points.push_back(read_point(s, "points", row, free));
    }
  }
  o.profile_points = static_cast<std::size_t>(s.integer("profile_points", 3, 201, 7));
  o.reoptimize = s.boolean("reoptimize", false);
  o.reoptimize_evaluations = static_cast<int>(s.integer("reoptimize_evaluations", 1, 10000, 20));
  return o;
}

DiagnosisJobSettings read_diagnosis(const Section& s) {
  s.only(kDiagnosisKeys);
  DiagnosisJobSettings d;
  d.evaluations = static_cast<int>(s.integer("evaluations", 1, 10000, d.evaluations));
  d.baseline_evaluations = static_cast<int>(s.integer("baseline_evaluations", 1, 10000, d.baseline_evaluations));
  d.noise_replicates = static_cast<int>(s.integer("noise_replicates", 0, 1000, d.noise_replicates));
  if (d.noise_replicates > 0 && d.noise_replicates < 3)
    s.error_at(s.node_of("noise_replicates"), "noise_replicates", "give 3 or more replicates (or 0: no noise probe)");
  d.algorithm = s.text("algorithm", d.algorithm);
  if (d.algorithm != "lm" && d.algorithm != "regression")
    s.error_at(s.node_of("algorithm"), "algorithm", fmt::format("'{}' is not one of lm, regression", d.algorithm));
  d.variant_tests = s.boolean("variant_tests", d.variant_tests);
  if (auto c = s.sub("selfcheck")) {
    c->only(kSelfCheckKeys);
    d.selfcheck.effects = c->texts("effects");
    d.selfcheck.include_null = c->boolean("include_null", true);
    d.selfcheck.withheld = c->texts("withheld");
    d.selfcheck.lab_packing_seed = static_cast<std::uint32_t>(c->integer("lab_packing_seed", 1, 1000000, 9001));
    d.selfcheck.measure_wall_forces = c->boolean("measure_wall_forces", false);
    d.selfcheck.start_from_fit = c->boolean("start_from_fit", true);
    d.selfcheck.blank_test = c->boolean("blank_test", false);
    if (auto planted = c->sub("planted"))
      for (const auto& key : planted->keys()) d.selfcheck.planted[key] = planted->number(key);
  }
  return d;
}

// [executor]: where the runs go. The Slurm fields are refused under kind = "local", where
// they would do nothing; names and sbatch options pass the checks of core/executor.hpp.
ExecutorSettings read_executor(const Section& s, int mpi_ranks, int parallel_runs) {
  s.only(kExecutorKeys);
  ExecutorSettings e;
  const std::string kind = s.text("kind", "local");
  const auto parsed = executor_kind_from_string(kind);
  if (!parsed) s.error_at(s.node_of("kind"), "kind", fmt::format("'{}' is not 'local' or 'slurm'", kind));
  e.kind = *parsed;
  e.retries = static_cast<int>(s.integer("retries", 0, 10, e.retries));
  if (e.kind == ExecutorSettings::Kind::local) {
    for (const auto& key : kExecutorKeys)
      if (key != "kind" && key != "retries" && s.has(key)) s.error_at(s.node_of(key), key, "does not apply to kind 'local'");
    return e;
  }
  e.max_queued = static_cast<int>(s.integer("max_queued", 1, 10000, parallel_runs));
  const auto slurm_name = [&](const std::string& key) {
    const std::string name = s.text(key, "");
    if (s.has(key))
      if (auto problem = slurm_name_problem(name)) s.error_at(s.node_of(key), key, *problem);
    return name;
  };
  e.slurm.partition = slurm_name("partition");
  e.slurm.account = slurm_name("account");
  if (s.has("time_limit_s")) e.slurm.time_limit_s = s.positive("time_limit_s");
  e.slurm.tasks_per_run = static_cast<int>(s.integer("tasks_per_run", 1, 4096, mpi_ranks));
  if (e.slurm.tasks_per_run < mpi_ranks)
    s.error_at(s.node_of("tasks_per_run"), "tasks_per_run",
               fmt::format("must be >= mpi_ranks ({}): each run's mpirun needs a task per rank", mpi_ranks));
  e.slurm.cpus_per_task = static_cast<int>(s.integer("cpus_per_task", 1, 1024, 1));
  e.slurm.extra_args = s.texts("extra_args");
  for (const auto& arg : e.slurm.extra_args)
    if (auto problem = sbatch_arg_problem(arg)) s.error_at(s.node_of("extra_args"), "extra_args", *problem);
  e.slurm.poll_interval_s = s.in_range("poll_interval_s", 0.1, 600, 1.0);
  return e;
}

// A blank run must reach the test's loads and be much stiffer than the specimen: the frame's
// travel from preload to target above half the specimen's is no frame (the grain file named
// by mistake, a sample left in the cylinder).
void check_blank_against(const FrameCompliance& frame, const TestCase& test, const Section& named) {
  const Protocol& p = test.scenario.protocol;
  if (frame.max_force_n < 0.5 * p.target_force_n)
    named.error_at(nullptr, "blank_test",
                   fmt::format("the blank run reaches {:.4g} N, under half the test's target {:.4g} N: run it to the target",
                               frame.max_force_n, p.target_force_n));
  const Branches specimen = split_branches(test.measured, p.preload_force_n);
  const double frame_travel = frame.travel_m(specimen.peak_force_n) - frame.travel_m(p.preload_force_n);
  if (frame_travel > 0.5 * specimen.peak_displacement_m)
    named.error_at(nullptr, "blank_test",
                   fmt::format("too soft for a blank run: it travels {:.3g} mm from the preload to {:.4g} N, against the "
                               "specimen's {:.3g} mm in {} (a blank run is the piston on the empty base)",
                               1e3 * frame_travel, specimen.peak_force_n, 1e3 * specimen.peak_displacement_m,
                               test.measurement_path.string()));
}

}  // namespace

SizeDistribution read_particles_section(const Section& s) { return read_particles(s); }
fs::path resolve_relative_to(const fs::path& base_file, const std::string& relative) { return resolve(base_file, relative); }

const std::vector<ConfigSection>& config_sections() {
  static const std::vector<ConfigSection> sections = {
      {"top level (job file)", kJobKeys},
      {"[apparatus]", kApparatusKeys},
      {"[protocol]", kProtocolKeys},
      {"[particles]", kParticlesKeys},
      {"[numerics]", kNumericsKeys},
      {"[numerics.fill]", kFillKeys},
      {"[[test]]", kTestKeys},
      {"[[free]]", kFreeKeys},
      {"[objective]", kObjectiveKeys},
      {"[optimizer]", kOptimizerKeys},
      {"[sensitivity]", kSensitivityKeys},
      {"[diagnosis]", kDiagnosisKeys},
      {"[diagnosis.selfcheck]", kSelfCheckKeys},
      {"[executor]", kExecutorKeys},
      {"top level (scenario file)", kScenarioKeys},
      {"top level (material file)", kMaterialKeys},
      {"material: [particle] and [wall]", kElasticKeys},
      {"material: [particle_particle] and [particle_wall]", kPairKeys},
  };
  static const std::vector<ConfigSection> all = [] {
    std::vector<ConfigSection> out = sections;
    for (const ConfigSection& c : rev_job_sections()) out.push_back(c);
    for (const ConfigSection& c : micromacro_job_sections()) out.push_back(c);
    for (const ConfigSection& c : dryer_job_sections()) out.push_back(c);
    return out;
  }();
  return all;
}

MaterialSet load_material_file(const fs::path& path) {
  const toml::table table = parse_toml_file(path);
  return read_material(Section(table, path.string(), ""));
}

Scenario load_scenario_file(const fs::path& path) {
  const toml::table table = parse_toml_file(path);
  Section root(table, path.string(), "");
  root.only(kScenarioKeys);
  Scenario s = read_scenario(root, path, nullptr);
  if (root.required_sub("apparatus").has("blank_test"))
    root.required_sub("apparatus").error_at(nullptr, "blank_test", "a blank test corrects a job's measurements; a scenario has none");
  s.packing_seed = static_cast<std::uint32_t>(root.in_range("packing_seed", 1, 1e6, 1));
  s.sample_mass_kg = root.number("sample_mass_kg", 0.0);
  return s;
}

CalibrationJob load_job_file(const fs::path& path) {
  const toml::table table = parse_toml_file(path);
  Section root(table, path.string(), "");
  root.only(kJobKeys);
  CalibrationJob job;
  job.source_path = path;
  job.name = root.text("name");
  job.engine = root.text("engine", "liggghts");
  if (job.engine != "liggghts" && job.engine != "native")
    root.error_at(nullptr, "engine", fmt::format("'{}' is not 'liggghts' or 'native'", job.engine));
  job.mpi_ranks = static_cast<int>(root.in_range("mpi_ranks", 1, 64, 1));
  job.parallel_runs = static_cast<int>(root.in_range("parallel_runs", 1, 64, 2));
  job.run_dir = resolve(path, root.text("run_dir", "runs/" + job.name));
  if (auto e = root.sub("executor")) job.executor = read_executor(*e, job.mpi_ranks, job.parallel_runs);
  const Scenario base = read_scenario(root, path, &job.packing_seeds);
  if (auto d = root.sub("diagnosis")) {
    job.diagnosis = read_diagnosis(*d);
    job.has_selfcheck = d->has("selfcheck");
  }

  const auto tests = root.array_of_tables("test");
  if (tests.empty()) root.error_at(nullptr, "test", "at least one [[test]] with a measurement is needed");
  for (const auto& t : tests) {
    t.only(kTestKeys);
    TestCase test;
    test.scenario = base;
    test.name = t.text("name");
    // A self-check makes its own (synthetic) measurements.
    const bool measured = !job.has_selfcheck || t.has("measurement");
    if (measured) test.measurement_path = resolve(path, t.text("measurement"));
    // A test in another apparatus than the job's (a joint fit of oedometer and chamber tests).
    if (auto a = t.sub("apparatus")) {
      if (a->has("blank_test")) a->error_at(nullptr, "blank_test", "belongs to the [[test]] itself (blank_test = ...)");
      test.scenario.apparatus = read_apparatus(*a);
      check_grains_fit(t, test.scenario);
    }
    if (t.has("diameter_m")) {
      if (test.scenario.apparatus.is_chamber())
        t.error_at(nullptr, "diameter_m", "this test's apparatus is a cuboid_chamber: set its width_m and thickness_m");
      test.scenario.apparatus.diameter_m = t.positive("diameter_m");
    }
    if (t.has("fill_height_m")) {
      test.scenario.apparatus.fill_height_m = t.positive("fill_height_m");
      test.scenario.apparatus.chamber.fill_height_m = test.scenario.apparatus.fill_height_m;
    }
    if (t.has("target_force_n")) test.scenario.protocol.target_force_n = t.positive("target_force_n");
    test.scenario.sample_mass_kg = t.number("sample_mass_kg", 0.0);
    if (test.scenario.apparatus.is_chamber() && test.scenario.sample_mass_kg != 0)
      t.error_at(nullptr, "sample_mass_kg", "a cuboid_chamber test is poured and levelled at its fill_height_m, not filled by mass");
    if (t.has("lateral_pressure_ratio")) test.measured_lateral_pressure_ratio = t.in_range("lateral_pressure_ratio", 0.01, 2.0);
    if (t.has("base_to_piston_ratio")) test.measured_base_to_piston_ratio = t.in_range("base_to_piston_ratio", 0.01, 1.0);
    // A bed levelled at the fill height and weighed: its bulk density, which the fill must match.
    if (t.has("weighed_mass_kg")) {
      if (test.scenario.sample_mass_kg > 0)
        t.error_at(t.node_of("weighed_mass_kg"), "weighed_mass_kg",
                   "is the mass of a levelled bed; this test is filled by its sample_mass_kg, which gives the bulk density "
                   "already");
      test.measured_bulk_density_kg_m3 =
          t.positive("weighed_mass_kg") / (cross_section_area_m2(test.scenario.apparatus) * test.scenario.apparatus.fill_height_m);
    }
    if (measured) {
      const InstronData data = read_instron_csv(test.measurement_path);
      test.measured = data.curve;
      test.measured_is_synthetic = data.synthetic;
      // The frame's travel from a blank test, the test's own or the apparatus's.
      const Section apparatus = root.required_sub("apparatus");
      const Section& named = t.has("blank_test") ? t : apparatus;
      if (named.has("blank_test")) {
        test.blank_test_path = resolve(path, named.text("blank_test"));
        test.frame = fit_blank_test(read_instron_csv(test.blank_test_path).curve, test.blank_test_path.string());
        check_blank_against(*test.frame, test, named);
        test.measured = subtract_frame(test.measured, *test.frame);
      }
    }
    job.tests.push_back(std::move(test));
  }

  const auto free = root.array_of_tables("free");
  if (free.empty()) root.error_at(nullptr, "free", "at least one [[free]] parameter is needed");
  for (auto f : free) {
    f.only(kFreeKeys);
    FreeParameter p;
    p.name = f.text("name");
    p.targets = f.texts("targets");
    if (p.targets.empty()) p.targets = default_targets(p.name);
    for (const auto& target : p.targets) {
      const auto& known = known_targets();
      if (std::find(known.begin(), known.end(), target) == known.end())
        f.error_at(nullptr, "targets", fmt::format("unknown target '{}' (known: {})", target, fmt::join(known, ", ")));
    }
    // Bounds and start take the unit of what the parameter sets ("2 MPa" for a shear modulus).
    if (const std::string unit = target_unit(p.targets.front()); unit != "1")
      for (const char* key : {"lower", "upper", "start"}) f.set_unit(key, unit);
    p.lower = f.number("lower");
    p.upper = f.number("upper");
    if (!(p.upper > p.lower)) f.error_at(nullptr, "upper", "must exceed lower");
    p.scale = read_scale(f);
    if (p.scale == Scale::log && !(p.lower > 0)) f.error_at(nullptr, "lower", "a log-scaled parameter needs lower > 0");
    p.start = f.number("start", p.scale == Scale::log ? std::sqrt(p.lower * p.upper) : 0.5 * (p.lower + p.upper));
    if (p.start < p.lower || p.start > p.upper) f.error_at(nullptr, "start", "must lie within [lower, upper]");
    job.free.push_back(p);
  }

  if (auto o = root.sub("objective")) {
    o->only(kObjectiveKeys);
    job.objective.grid_points = static_cast<int>(o->in_range("grid_points", 5, 1000, 40));
    job.objective.loading_weight = o->in_range("loading_weight", 0, 1e6, 1);
    job.objective.unloading_weight = o->in_range("unloading_weight", 0, 1e6, 1);
    job.objective.loading_start_fraction = o->in_range("loading_start_fraction", 0, 0.9, 0.1);
    job.objective.lateral_pressure_ratio_weight = o->in_range("lateral_pressure_ratio_weight", 0, 1e6, 1);
    job.objective.base_to_piston_ratio_weight = o->in_range("base_to_piston_ratio_weight", 0, 1e6, 1);
  }
  if (auto o = root.sub("optimizer")) {
    o->only(kOptimizerKeys);
    job.optimizer.algorithm = o->text("algorithm", "lm");
    const std::set<std::string> algorithms{"lm", "regression", "bobyqa", "neldermead", "sbplx", "cobyla", "crs2", "isres", "direct"};
    if (!algorithms.count(job.optimizer.algorithm))
      o->error_at(nullptr, "algorithm", fmt::format("'{}' is not one of lm, regression, bobyqa, neldermead, sbplx, cobyla, crs2, isres, direct",
                                                    job.optimizer.algorithm));
    job.optimizer.max_evaluations = static_cast<int>(o->in_range("max_evaluations", 1, 100000, 40));
    job.optimizer.relative_x_tolerance = o->positive("relative_x_tolerance", 1e-3);
    job.optimizer.relative_f_tolerance = o->positive("relative_f_tolerance", 1e-4);
    job.optimizer.initial_step = o->in_range("initial_step", 1e-4, 0.5, 0.15);
    job.optimizer.random_seed = static_cast<unsigned>(o->in_range("random_seed", 0, 1e9, 1));
    job.optimizer.jacobian_step = o->in_range("jacobian_step", 1e-3, 0.25, 0.03);
  }
  if (auto o = root.sub("sensitivity")) job.sensitivity = read_sensitivity(*o, job.free);
  return job;
}

}  // namespace graincal
