#include "io/micromacro_job.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/toml_section.hpp"

namespace graincal {
namespace {

using Keys = std::vector<std::string>;
const Keys kMicroMacroKeys = {"name", "engine", "run_dir", "parallel_runs", "specimen", "contact", "protocol", "numerics"};
const Keys kSpecimenKeys = {"particle_count", "mean_radius_m", "radius_spread", "density_kg_m3", "initial_solid_fraction"};
const Keys kContactKeys = {"normal_stiffnesses_n_m", "stiffness_ratios", "friction", "restitution"};
const Keys kProtocolKeys = {"confining_pressure_pa", "strain_window_start", "strain_window", "loading_strain",
                            "window_crossings"};
const Keys kNumericsKeys = {"timestep_fraction", "servo_speed", "servo_band", "compaction_speed_fraction",
                            "stress_tolerance", "unbalanced_force_tolerance", "wall_time_limit_s", "packing_seed"};

}  // namespace

const std::vector<ConfigSection>& micromacro_job_sections() {
  static const std::vector<ConfigSection> sections = {
      {"top level (micro-macro job file)", kMicroMacroKeys},
      {"micro-macro job: [specimen]", kSpecimenKeys},
      {"micro-macro job: [contact]", kContactKeys},
      {"micro-macro job: [protocol]", kProtocolKeys},
      {"micro-macro job: [numerics]", kNumericsKeys},
  };
  return sections;
}

MicroMacroJob load_micromacro_job(const std::filesystem::path& path) {
  const toml::table table = parse_toml_file(path);
  const Section root(table, path.string(), "");
  root.only(kMicroMacroKeys);
  MicroMacroJob job;
  job.source_path = path;
  job.name = root.text("name");
  job.run_dir = resolve_relative_to(path, root.text("run_dir", "runs/" + job.name));
  job.parallel_runs = static_cast<int>(root.integer("parallel_runs", 1, 64, 2));
  job.engine = root.text("engine", job.engine);
  if (job.engine != "native" && job.engine != "liggghts")
    root.error_at(nullptr, "engine", fmt::format("'{}' is not 'native' or 'liggghts'", job.engine));
  TriaxialTest& t = job.base;
  if (auto s = root.sub("specimen")) {
    s->only(kSpecimenKeys);
    TriaxialSpecimen& sp = t.specimen;
    sp.particle_count = static_cast<std::size_t>(s->integer("particle_count", 20, 1000000, static_cast<long>(sp.particle_count)));
    sp.mean_radius_m = s->positive("mean_radius_m", sp.mean_radius_m);
    sp.radius_spread = s->in_range("radius_spread", 0, 0.45, sp.radius_spread);
    sp.density_kg_m3 = s->positive("density_kg_m3", sp.density_kg_m3);
    sp.initial_solid_fraction = s->in_range("initial_solid_fraction", 0.01, 0.3, sp.initial_solid_fraction);
  }
  if (auto c = root.sub("contact")) {
    c->only(kContactKeys);
    if (c->has("normal_stiffnesses_n_m")) job.normal_stiffnesses_n_per_m = c->sweep_values("normal_stiffnesses_n_m", 1e-6, 1e12);
    if (c->has("stiffness_ratios")) job.stiffness_ratios = c->sweep_values("stiffness_ratios", 0.01, 10);
    t.contact.friction = c->in_range("friction", 0, 10, t.contact.friction);
    t.contact.restitution = c->number("restitution", t.contact.restitution);
    // core/pair_coefficients.hpp linear_pair: LIGGGHTS' range of restitution.
    if (!(t.contact.restitution > 0.05 && t.contact.restitution <= 1))
      c->error_at(nullptr, "restitution", fmt::format("must be in (0.05, 1], got {}", t.contact.restitution));
  }
  if (auto p = root.sub("protocol")) {
    p->only(kProtocolKeys);
    TriaxialProtocol& pr = t.protocol;
    pr.confining_pressure_pa = p->positive("confining_pressure_pa", pr.confining_pressure_pa);
    pr.strain_window_start = p->in_range("strain_window_start", 0, 10, pr.strain_window_start);
    pr.strain_window = p->positive("strain_window", pr.strain_window);
    pr.loading_strain = p->positive("loading_strain", pr.loading_strain);
    pr.window_crossings = p->positive("window_crossings", pr.window_crossings);
    if (pr.strain_window <= pr.strain_window_start)
      p->error_at(nullptr, "strain_window", "must be above strain_window_start");
    if (pr.loading_strain < pr.strain_window) p->error_at(nullptr, "loading_strain", "must not be below strain_window");
  }
  if (auto n = root.sub("numerics")) {
    n->only(kNumericsKeys);
    TriaxialNumerics& nu = t.numerics;
    nu.timestep_fraction = n->in_range("timestep_fraction", 0.001, 0.2, nu.timestep_fraction);
    nu.servo_speed = n->positive("servo_speed", nu.servo_speed);
    nu.servo_band = n->in_range("servo_band", 1e-3, 1, nu.servo_band);
    nu.compaction_speed_fraction = n->in_range("compaction_speed_fraction", 1e-6, 0.1, nu.compaction_speed_fraction);
    nu.stress_tolerance = n->in_range("stress_tolerance", 1e-4, 0.2, nu.stress_tolerance);
    nu.unbalanced_force_tolerance = n->in_range("unbalanced_force_tolerance", 1e-6, 0.1, nu.unbalanced_force_tolerance);
    nu.wall_time_limit_s = n->positive("wall_time_limit_s", nu.wall_time_limit_s);
    t.packing_seed = static_cast<std::uint32_t>(n->integer("packing_seed", 1, 1000000, t.packing_seed));
  }
  return job;
}

}  // namespace graincal
