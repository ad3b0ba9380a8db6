#include "core/scenario_json.hpp"

namespace graincal {
namespace {
nlohmann::json to_json(const ElasticMaterial& m) {
  return {{"name", m.name}, {"shear_modulus_pa", m.shear_modulus_pa}, {"poisson_ratio", m.poisson_ratio},
          {"density_kg_m3", m.density_kg_m3}};
}
nlohmann::json to_json(const PairProperties& p) {
  return {{"restitution", p.restitution}, {"static_friction", p.static_friction},
          {"rolling_friction", p.rolling_friction}};
}
}  // namespace

nlohmann::json to_json(const MaterialSet& m) {
  return {{"name", m.name},
          {"particle", to_json(m.particle)},
          {"wall", to_json(m.wall)},
          {"particle_particle", to_json(m.particle_particle)},
          {"particle_wall", to_json(m.particle_wall)},
          {"source", m.source}};
}

nlohmann::json to_json(const Scenario& s) {
  const auto& f = s.numerics.fill;
  nlohmann::json j = {
      {"material", to_json(s.material)},
      {"fill_material", to_json(s.fill_material)},
      {"sizes", {{"radius_m", s.sizes.radius_m}, {"mass_fraction", s.sizes.mass_fraction}}},
      {"apparatus",
       {{"diameter_m", s.apparatus.diameter_m}, {"height_m", s.apparatus.height_m},
        {"fill_height_m", s.apparatus.fill_height_m}}},
      {"protocol",
       {{"preload_force_n", s.protocol.preload_force_n}, {"preload_speed_m_s", s.protocol.preload_speed_m_s},
        {"target_force_n", s.protocol.target_force_n}, {"loading_speed_m_s", s.protocol.loading_speed_m_s},
        {"unloading_speed_m_s", s.protocol.unloading_speed_m_s}, {"end_force_n", s.protocol.end_force_n}}},
      {"numerics",
       {{"timestep_rayleigh_fraction", s.numerics.timestep_rayleigh_fraction},
        {"piston_speedup", s.numerics.piston_speedup},
        {"preload_speedup", s.numerics.preload_speedup},
        {"output_interval_s", s.numerics.output_interval_s},
        {"vtk_output", s.numerics.vtk_output},
        {"vtk_interval_s", s.numerics.vtk_interval_s},
        {"fill",
         {{"insertion_height_m", f.insertion_height_m}, {"insertion_time_s", f.insertion_time_s},
          {"settle_time_s", f.settle_time_s},
          {"kinetic_energy_settled_j_per_particle", f.kinetic_energy_settled_j_per_particle},
          {"fill_with_reference_material", f.fill_with_reference_material}}}}},
      {"packing_seed", s.packing_seed},
      {"sample_mass_kg", s.sample_mass_kg},
      {"compliance_m_per_n", s.compliance_m_per_n},
  };
  // Written only when set, so that unperturbed runs keep their cache keys.
  if (s.perturbation != 0) j["perturbation"] = s.perturbation;
  // Written only when present, so that the cache keys of every elastic scenario stay as they were.
  if (s.contact_plasticity_ratio != 0) j["contact_plasticity_ratio"] = s.contact_plasticity_ratio;
  if (s.cohesion_energy_density_j_m3 != 0) j["cohesion_energy_density_j_m3"] = s.cohesion_energy_density_j_m3;
  if (s.sizes.clumps()) j["sizes"]["clump_aspect_ratio"] = s.sizes.clump_aspect_ratio;
  if (s.numerics.approach_speedup != 0) j["numerics"]["approach_speedup"] = s.numerics.approach_speedup;
  if (f.pour_drop_height_m != 0) j["numerics"]["fill"]["pour_drop_height_m"] = f.pour_drop_height_m;
  if (s.apparatus.is_chamber()) {
    const CuboidChamber& c = s.apparatus.chamber;
    j["apparatus"] = {{"type", "cuboid_chamber"},         {"width_m", c.width_m},
                      {"thickness_m", c.thickness_m},     {"height_m", s.apparatus.height_m},
                      {"fill_height_m", s.apparatus.fill_height_m}, {"wall_floor_gap_m", c.wall_floor_gap_m},
                      {"pour_width_fraction", c.pour_width_fraction}};
  }
  return j;
}

nlohmann::json to_json(const SimulationResult& r) {
  const auto& t = r.series;
  return {{"series",
           {{"time_s", t.time_s}, {"stage", t.stage}, {"piston_z_m", t.piston_z_m},
            {"piston_force_n", t.piston_force_n}, {"base_force_n", t.base_force_n},
            {"wall_vertical_force_n", t.wall_vertical_force_n}, {"wall_radial_force_n", t.wall_radial_force_n},
            {"kinetic_energy_j", t.kinetic_energy_j}, {"bed_height_m", t.bed_height_m}}},
          {"particle_count", r.particle_count},
          {"particle_mass_kg", r.particle_mass_kg},
          {"fill_porosity", r.fill_porosity},
          {"bed_height_after_fill_m", r.bed_height_after_fill_m},
          {"max_overlap_ratio", r.max_overlap_ratio},
          {"mean_overlap_ratio", r.mean_overlap_ratio},
          {"timestep_s", r.timestep_s},
          {"rayleigh_time_s", r.rayleigh_time_s},
          {"steps", r.steps},
          {"wall_time_s", r.wall_time_s},
          {"engine", r.engine},
          {"engine_version", r.engine_version}};
}

SimulationResult simulation_result_from_json(const nlohmann::json& j) {
  SimulationResult r;
  const auto& s = j.at("series");
  s.at("time_s").get_to(r.series.time_s);
  s.at("stage").get_to(r.series.stage);
  s.at("piston_z_m").get_to(r.series.piston_z_m);
  s.at("piston_force_n").get_to(r.series.piston_force_n);
  s.at("base_force_n").get_to(r.series.base_force_n);
  s.at("wall_vertical_force_n").get_to(r.series.wall_vertical_force_n);
  s.at("wall_radial_force_n").get_to(r.series.wall_radial_force_n);
  s.at("kinetic_energy_j").get_to(r.series.kinetic_energy_j);
  s.at("bed_height_m").get_to(r.series.bed_height_m);
  r.particle_count = j.at("particle_count");
  r.particle_mass_kg = j.at("particle_mass_kg");
  r.fill_porosity = j.at("fill_porosity");
  r.bed_height_after_fill_m = j.at("bed_height_after_fill_m");
  r.max_overlap_ratio = j.at("max_overlap_ratio");
  r.mean_overlap_ratio = j.at("mean_overlap_ratio");
  r.timestep_s = j.at("timestep_s");
  r.rayleigh_time_s = j.at("rayleigh_time_s");
  r.steps = j.at("steps");
  r.wall_time_s = j.at("wall_time_s");
  r.engine = j.at("engine");
  r.engine_version = j.at("engine_version");
  return r;
}

}  // namespace graincal
