#include "core/chamber.hpp"

#include <algorithm>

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
