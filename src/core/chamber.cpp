#include "core/chamber.hpp"

#include <algorithm>

#include "core/error.hpp"
#include "core/scenario_json.hpp"

namespace graincal {

double chamber_timestep_s(const ChamberTest& t) {
  return t.numerics.timestep_rayleigh_fraction * rayleigh_time_s(t.material.particle, t.sizes.min_radius_m());
}

ChamberPour chamber_pour(const ChamberTest& t) {
  const CuboidChamber& c = t.chamber;
  ChamberPour p;
  p.width_m = c.pour_width_fraction * c.width_m;
  p.solid_m3 = 0.6 * 1.15 * c.width_m * c.thickness_m * c.fill_height_m;
  p.column_top_m = std::max(c.height_m, p.solid_m3 / (t.numerics.insertion_volume_fraction * p.width_m * c.thickness_m) +
                                            2 * t.sizes.max_radius_m());
  return p;
}

ChamberTest chamber_test_of(const Scenario& s) {
  if (!s.apparatus.is_chamber()) throw ConfigError("chamber_test_of: the scenario's apparatus is not a cuboid chamber");
  if (s.sizes.clumps()) throw ConfigError("a cuboid_chamber test takes spheres (no clump_aspect_ratio)");
  if (s.contact_plasticity_ratio != 0 || s.cohesion_energy_density_j_m3 != 0 || s.compliance_m_per_n != 0 ||
      s.sample_mass_kg != 0 || s.perturbation != 0)
    throw ConfigError(
        "a cuboid_chamber test runs the elastic grains of its material, filled to its fill height (no plasticity, cohesion, "
        "compliance, sample mass or perturbation)");
  ChamberTest t;
  t.material = s.material;
  t.sizes = s.sizes;
  t.chamber = s.apparatus.chamber;
  t.chamber.height_m = s.apparatus.height_m;
  t.chamber.fill_height_m = s.apparatus.fill_height_m;
  const double area = t.chamber.width_m * t.chamber.thickness_m;
  t.protocol.lid_speed_m_s = s.protocol.loading_speed_m_s;
  t.protocol.target_pressure_pa = s.protocol.target_force_n / area;
  t.protocol.end_pressure_pa = s.protocol.end_force_n / area;
  t.numerics.timestep_rayleigh_fraction = s.numerics.timestep_rayleigh_fraction;
  t.numerics.lid_speedup = s.numerics.piston_speedup;
  t.numerics.output_interval_s = s.numerics.output_interval_s;
  t.numerics.settle_time_s = s.numerics.fill.settle_time_s;
  t.numerics.kinetic_energy_settled_j_per_particle = s.numerics.fill.kinetic_energy_settled_j_per_particle;
  t.numerics.wall_time_limit_s = s.numerics.wall_time_limit_s;
  t.packing_seed = s.packing_seed;
  return t;
}

SimulationResult simulation_result_of(const ChamberResult& r, const Scenario& scenario) {
  SimulationResult out;
  const ChamberSeries& c = r.series;
  TimeSeries& t = out.series;
  t.time_s = c.time_s;
  t.stage = c.stage;
  t.piston_z_m = c.lid_z_m;
  t.piston_force_n = c.lid_force_n;
  t.base_force_n = c.base_force_n;
  t.wall_vertical_force_n = c.wall_vertical_force_n;
  t.kinetic_energy_j = c.kinetic_energy_j;
  t.wall_radial_force_n.assign(c.size(), 0.0);
  for (const auto& wall : c.wall_normal_force_n)
    for (std::size_t k = 0; k < c.size() && k < wall.size(); ++k) t.wall_radial_force_n[k] += wall[k];
  t.bed_height_m.assign(c.size(), scenario.apparatus.fill_height_m);
  out.particle_count = r.particle_count;
  out.particle_mass_kg = r.particle_mass_kg;
  out.fill_porosity = r.fill_porosity;
  out.bed_height_after_fill_m = scenario.apparatus.fill_height_m;
  out.max_overlap_ratio = r.max_overlap_ratio;
  out.timestep_s = r.timestep_s;
  out.rayleigh_time_s = rayleigh_time_s(scenario.material.particle, scenario.sizes.min_radius_m());
  out.steps = r.steps;
  out.wall_time_s = r.wall_time_s;
  return out;
}

nlohmann::json to_json(const ChamberTest& t) {
  const CuboidChamber& c = t.chamber;
  const ChamberNumerics& n = t.numerics;
  return {{"apparatus", "cuboid_chamber"},
          {"material", to_json(t.material)},
          {"sizes", {{"radius_m", t.sizes.radius_m}, {"mass_fraction", t.sizes.mass_fraction}}},
          {"chamber",
           {{"width_m", c.width_m}, {"height_m", c.height_m}, {"thickness_m", c.thickness_m},
            {"wall_floor_gap_m", c.wall_floor_gap_m}, {"fill_height_m", c.fill_height_m},
            {"pour_width_fraction", c.pour_width_fraction}}},
          {"protocol",
           {{"lid_speed_m_s", t.protocol.lid_speed_m_s}, {"target_pressure_pa", t.protocol.target_pressure_pa},
            {"end_pressure_pa", t.protocol.end_pressure_pa}}},
          {"numerics",
           {{"timestep_rayleigh_fraction", n.timestep_rayleigh_fraction}, {"lid_speedup", n.lid_speedup},
            {"output_interval_s", n.output_interval_s}, {"insertion_volume_fraction", n.insertion_volume_fraction},
            {"settle_time_s", n.settle_time_s},
            {"kinetic_energy_settled_j_per_particle", n.kinetic_energy_settled_j_per_particle}}},
          {"packing_seed", t.packing_seed}};
}

nlohmann::json to_json(const ChamberResult& r) {
  const ChamberSeries& s = r.series;
  nlohmann::json walls = nlohmann::json::array();
  for (const auto& w : s.wall_normal_force_n) walls.push_back(w);
  return {{"series",
           {{"time_s", s.time_s}, {"stage", s.stage}, {"lid_z_m", s.lid_z_m}, {"lid_force_n", s.lid_force_n},
            {"base_force_n", s.base_force_n}, {"wall_normal_force_n", walls},
            {"wall_vertical_force_n", s.wall_vertical_force_n}, {"kinetic_energy_j", s.kinetic_energy_j}}},
          {"particle_count", r.particle_count},
          {"particle_mass_kg", r.particle_mass_kg},
          {"solid_volume_m3", r.solid_volume_m3},
          {"fill_porosity", r.fill_porosity},
          {"max_overlap_ratio", r.max_overlap_ratio},
          {"timestep_s", r.timestep_s},
          {"steps", r.steps},
          {"particle_steps", r.particle_steps},
          {"wall_time_s", r.wall_time_s}};
}

ChamberResult chamber_result_from_json(const nlohmann::json& j) {
  ChamberResult r;
  const auto& s = j.at("series");
  s.at("time_s").get_to(r.series.time_s);
  s.at("stage").get_to(r.series.stage);
  s.at("lid_z_m").get_to(r.series.lid_z_m);
  s.at("lid_force_n").get_to(r.series.lid_force_n);
  s.at("base_force_n").get_to(r.series.base_force_n);
  const auto& walls = s.at("wall_normal_force_n");
  for (int w = 0; w < ChamberSeries::kWalls; ++w) walls.at(static_cast<std::size_t>(w)).get_to(r.series.wall_normal_force_n[w]);
  s.at("wall_vertical_force_n").get_to(r.series.wall_vertical_force_n);
  s.at("kinetic_energy_j").get_to(r.series.kinetic_energy_j);
  r.particle_count = j.at("particle_count");
  r.particle_mass_kg = j.at("particle_mass_kg");
  r.solid_volume_m3 = j.at("solid_volume_m3");
  r.fill_porosity = j.at("fill_porosity");
  r.max_overlap_ratio = j.at("max_overlap_ratio");
  r.timestep_s = j.at("timestep_s");
  r.steps = j.at("steps");
  r.particle_steps = j.at("particle_steps");
  r.wall_time_s = j.at("wall_time_s");
  return r;
}

}  // namespace graincal
