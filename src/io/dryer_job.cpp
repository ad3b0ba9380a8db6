#include "io/dryer_job.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "io/toml_section.hpp"

namespace graincal {
namespace {

using Keys = std::vector<std::string>;
const Keys kSweepJobKeys = {"name", "engine", "run_dir", "parallel_runs", "material", "apparatus", "grain", "sweep", "flow", "numerics"};
const Keys kApparatusKeys = {"type", "width_m", "depth_m", "baffle_count", "baffle_spacing_m", "baffle_angle_deg", "baffle_length_m"};
const Keys kGrainKeys = {"member_radius_m", "clump_aspect_ratio"};
const Keys kSweepKeys = {"grain_wall_friction", "particle_friction"};
const Keys kFlowKeys = {"settle_s", "warm_up_s", "measure_s", "sample_interval_s", "dead_zone_interval_s",
                        "dead_speed_fraction", "bin_size_m", "fill_solid_fraction"};
const Keys kNumericsKeys = {"timestep_fraction", "stiffness_scale", "wall_time_limit_s", "packing_seed"};

}  // namespace

const std::vector<ConfigSection>& dryer_job_sections() {
  static const std::vector<ConfigSection> sections = {
      {"top level (sweep job file)", kSweepJobKeys},
      {"sweep job: [apparatus]", kApparatusKeys},
      {"sweep job: [grain]", kGrainKeys},
      {"sweep job: [sweep]", kSweepKeys},
      {"sweep job: [flow]", kFlowKeys},
      {"sweep job: [numerics]", kNumericsKeys},
  };
  return sections;
}

DryerJob load_dryer_job(const std::filesystem::path& path) {
  const toml::table table = parse_toml_file(path);
  const Section root(table, path.string(), "");
  root.only(kSweepJobKeys);
  DryerJob job;
  job.source_path = path;
  job.name = root.text("name");
  job.run_dir = resolve_relative_to(path, root.text("run_dir", "runs/" + job.name));
  job.parallel_runs = static_cast<int>(root.integer("parallel_runs", 1, 64, 2));
  job.engine = root.text("engine", job.engine);
  if (job.engine != "native" && job.engine != "liggghts")
    root.error_at(nullptr, "engine", fmt::format("'{}' is not 'native' or 'liggghts'", job.engine));
  DryerTest& t = job.base;
  t.material = load_material_file(resolve_relative_to(path, root.text("material")));

  const Section a = root.required_sub("apparatus");
  a.only(kApparatusKeys);
  const std::string type = a.text("type");
  if (type != "dryer_channel")
    a.error_at(nullptr, "type", fmt::format("'{}' is not an apparatus calib sweep runs (dryer_channel)", type));
  DryerChannel& c = t.channel;
  c.width_m = a.positive("width_m", c.width_m);
  c.depth_m = a.positive("depth_m", c.depth_m);
  c.baffle_count = static_cast<std::size_t>(a.integer("baffle_count", 1, 100, static_cast<long>(c.baffle_count)));
  c.baffle_spacing_m = a.positive("baffle_spacing_m", c.baffle_spacing_m);
  c.baffle_angle_deg = a.number("baffle_angle_deg", c.baffle_angle_deg);
  c.baffle_length_m = a.positive("baffle_length_m", c.baffle_length_m);
  std::optional<Section> g = root.sub("grain"), s = root.sub("sweep"), f = root.sub("flow"), n = root.sub("numerics");
  if (g) {
    g->only(kGrainKeys);
    t.grain.member_radius_m = g->positive("member_radius_m", t.grain.member_radius_m);
    t.grain.clump_aspect_ratio = g->number("clump_aspect_ratio", t.grain.clump_aspect_ratio);
  }
  if (s) {
    s->only(kSweepKeys);
    if (s->has("grain_wall_friction")) job.wall_frictions = s->sweep_values("grain_wall_friction", 0, 2);
    if (s->has("particle_friction")) job.particle_frictions = s->sweep_values("particle_friction", 0, 2);
  }
  if (f) {
    f->only(kFlowKeys);
    DryerFlow& fl = t.flow;
    fl.settle_s = f->number("settle_s", fl.settle_s);
    fl.warm_up_s = f->number("warm_up_s", fl.warm_up_s);
    fl.measure_s = f->positive("measure_s", fl.measure_s);
    fl.sample_interval_s = f->number("sample_interval_s", fl.sample_interval_s);
    fl.dead_zone_interval_s = f->number("dead_zone_interval_s", fl.dead_zone_interval_s);
    fl.dead_speed_fraction = f->number("dead_speed_fraction", fl.dead_speed_fraction);
    fl.bin_size_m = f->number("bin_size_m", fl.bin_size_m);
    fl.fill_solid_fraction = f->number("fill_solid_fraction", fl.fill_solid_fraction);
  }
  if (n) {
    n->only(kNumericsKeys);
    t.numerics.timestep_fraction = n->number("timestep_fraction", t.numerics.timestep_fraction);
    t.numerics.stiffness_scale = n->number("stiffness_scale", t.numerics.stiffness_scale);
    t.numerics.wall_time_limit_s = n->positive("wall_time_limit_s", t.numerics.wall_time_limit_s);
    t.packing_seed = static_cast<std::uint32_t>(n->integer("packing_seed", 1, 1000000, t.packing_seed));
  }
  // The channel's own checks (core/dryer.hpp), named at the field they come from; the sweep's
  // frictions are checked above.
  if (const auto problem = find_dryer_problem(t)) {
    const Section* at = problem->section == "apparatus" ? &a
                        : problem->section == "grain" && g   ? &*g
                        : problem->section == "flow" && f    ? &*f
                        : problem->section == "numerics" && n ? &*n
                                                              : &root;
    // A default that no longer fits names the section it lives in.
    const std::string field = at == &root ? problem->section + "." + problem->field : problem->field;
    at->error_at(nullptr, field, problem->message);
  }
  return job;
}

}  // namespace graincal
