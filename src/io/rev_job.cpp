#include "io/rev_job.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "io/toml_section.hpp"

namespace graincal {
namespace {

using Keys = std::vector<std::string>;
const Keys kRevKeys = {"name", "engine", "material", "run_dir", "parallel_runs", "particles", "chamber", "lid", "numerics", "analysis"};
const Keys kChamberKeys = {"width_m", "height_m", "thicknesses_m", "wall_floor_gap_m", "fill_height_m", "pour_width_fraction"};
const Keys kLidKeys = {"lid_speed_m_s", "target_pressure_pa", "end_pressure_pa"};
const Keys kRevNumericsKeys = {"timestep_rayleigh_fraction", "lid_speedup", "output_interval_s", "insertion_volume_fraction",
                               "settle_time_s", "kinetic_energy_settled_j_per_particle", "wall_time_limit_s", "packing_seeds"};
const Keys kRevAnalysisKeys = {"seating_pressure_pa", "unloading_fraction", "ratio_pressure_pa", "step_pressure_pa",
                               "significance", "equivalence_margin"};

}  // namespace

const std::vector<ConfigSection>& rev_job_sections() {
  static const std::vector<ConfigSection> sections = {
      {"top level (REV job file)", kRevKeys},
      {"REV job: [chamber]", kChamberKeys},
      {"REV job: [lid]", kLidKeys},
      {"REV job: [numerics]", kRevNumericsKeys},
      {"REV job: [analysis]", kRevAnalysisKeys},
  };
  return sections;
}

RevJob load_rev_job(const std::filesystem::path& path) {
  const toml::table table = parse_toml_file(path);
  const Section root(table, path.string(), "");
  root.only(kRevKeys);
  RevJob job;
  job.source_path = path;
  job.name = root.text("name");
  job.run_dir = resolve_relative_to(path, root.text("run_dir", "runs/" + job.name));
  job.parallel_runs = static_cast<int>(root.integer("parallel_runs", 1, 64, 2));
  job.engine = root.text("engine", job.engine);
  if (job.engine != "native" && job.engine != "liggghts")
    root.error_at(nullptr, "engine", fmt::format("'{}' is not 'native' or 'liggghts'", job.engine));
  ChamberTest& t = job.base;
  t.material = load_material_file(resolve_relative_to(path, root.text("material")));
  t.sizes = read_particles_section(root.required_sub("particles"));
  if (t.sizes.clumps()) root.error_at(nullptr, "particles", "the chamber takes spheres (no clump_aspect_ratio)");

  const Section c = root.required_sub("chamber");
  c.only(kChamberKeys);
  CuboidChamber& box = t.chamber;
  box.width_m = c.positive("width_m", box.width_m);
  box.height_m = c.positive("height_m", box.height_m);
  box.fill_height_m = c.positive("fill_height_m", box.height_m);
  if (box.fill_height_m > box.height_m) c.error_at(nullptr, "fill_height_m", "must not exceed height_m");
  box.wall_floor_gap_m = c.number("wall_floor_gap_m", box.wall_floor_gap_m);
  if (box.wall_floor_gap_m < 0 || box.wall_floor_gap_m >= t.sizes.min_radius_m())
    c.error_at(nullptr, "wall_floor_gap_m",
               fmt::format("must be in [0, {:.4g} mm) (below the smallest grain's radius, or grains pass under the wall)",
                           1e3 * t.sizes.min_radius_m()));
  box.pour_width_fraction = c.in_range("pour_width_fraction", 0.05, 1.0, box.pour_width_fraction);
  const double d = 2 * t.sizes.max_radius_m();
  if (c.has("thicknesses_m")) job.thicknesses_m = c.numbers("thicknesses_m");
  std::sort(job.thicknesses_m.begin(), job.thicknesses_m.end());
  for (double v : job.thicknesses_m)
    if (!(v > d)) c.error_at(nullptr, "thicknesses_m", fmt::format("{:.4g} mm does not take a grain of {:.4g} mm", 1e3 * v, 1e3 * d));
  if (std::adjacent_find(job.thicknesses_m.begin(), job.thicknesses_m.end()) != job.thicknesses_m.end())
    c.error_at(nullptr, "thicknesses_m", "a thickness is listed twice");
  if (box.pour_width_fraction * box.width_m <= d)
    c.error_at(nullptr, "pour_width_fraction", "the pour's part of the width does not take a grain");

  if (auto l = root.sub("lid")) {
    l->only(kLidKeys);
    t.protocol.lid_speed_m_s = l->positive("lid_speed_m_s", t.protocol.lid_speed_m_s);
    t.protocol.target_pressure_pa = l->positive("target_pressure_pa", t.protocol.target_pressure_pa);
    t.protocol.end_pressure_pa = l->positive("end_pressure_pa", t.protocol.end_pressure_pa);
    if (t.protocol.end_pressure_pa >= t.protocol.target_pressure_pa)
      l->error_at(nullptr, "end_pressure_pa", "must be below target_pressure_pa");
  }
  if (auto n = root.sub("numerics")) {
    n->only(kRevNumericsKeys);
    ChamberNumerics& num = t.numerics;
    num.timestep_rayleigh_fraction = n->in_range("timestep_rayleigh_fraction", 0.01, 0.5, num.timestep_rayleigh_fraction);
    num.lid_speedup = n->positive("lid_speedup", num.lid_speedup);
    num.output_interval_s = n->positive("output_interval_s", num.output_interval_s);
    num.insertion_volume_fraction = n->in_range("insertion_volume_fraction", 0.01, 0.3, num.insertion_volume_fraction);
    num.settle_time_s = n->positive("settle_time_s", num.settle_time_s);
    num.kinetic_energy_settled_j_per_particle =
        n->positive("kinetic_energy_settled_j_per_particle", num.kinetic_energy_settled_j_per_particle);
    num.wall_time_limit_s = n->positive("wall_time_limit_s", num.wall_time_limit_s);
    if (n->has("packing_seeds")) {
      job.packing_seeds.clear();
      for (double v : n->numbers("packing_seeds")) {
        if (v < 1 || v != std::floor(v) || v > 1e6) n->error_at(nullptr, "packing_seeds", "seeds are integers 1..1000000");
        job.packing_seeds.push_back(static_cast<std::uint32_t>(v));
      }
      if (job.packing_seeds.size() < 2)
        n->error_at(nullptr, "packing_seeds", "the REV test compares seed scatter: it needs at least two seeds");
    }
  }
  if (auto a = root.sub("analysis")) {
    a->only(kRevAnalysisKeys);
    ChamberAnalysisSettings& s = job.analysis;
    s.seating_pressure_pa = a->positive("seating_pressure_pa", s.seating_pressure_pa);
    s.unloading_fraction = a->in_range("unloading_fraction", 0.05, 1.0, s.unloading_fraction);
    s.ratio_pressure_pa = a->positive("ratio_pressure_pa", s.ratio_pressure_pa);
    s.step_pressure_pa = a->positive("step_pressure_pa", s.step_pressure_pa);
    job.significance = a->in_range("significance", 1e-4, 0.5, job.significance);
    job.equivalence_margin = a->in_range("equivalence_margin", 1e-3, 1.0, job.equivalence_margin);
    if (s.ratio_pressure_pa >= t.protocol.target_pressure_pa)
      a->error_at(nullptr, "ratio_pressure_pa", "must be below the lid's target_pressure_pa");
  }
  return job;
}

}  // namespace graincal
