#include "core/triaxial.hpp"

#include <cmath>
#include <numbers>

namespace graincal {

namespace {
double sphere_mass_kg(double radius_m, double density_kg_m3) {
  return density_kg_m3 * (4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m);
}
}  // namespace

double contact_strain_scale(const TriaxialTest& t) {
  return t.protocol.confining_pressure_pa * 2 * t.specimen.mean_radius_m / t.contact.normal_stiffness_n_per_m;
}

double mean_grain_mass_kg(const TriaxialTest& t) { return sphere_mass_kg(t.specimen.mean_radius_m, t.specimen.density_kg_m3); }

double chain_speed_m_s(const TriaxialTest& t) {
  const double m = mean_grain_mass_kg(t);
  return 2 * t.specimen.mean_radius_m * std::sqrt(t.contact.normal_stiffness_n_per_m / m);
}

double servo_top_speed_m_s(const TriaxialTest& t) {
  return t.numerics.servo_speed * contact_strain_scale(t) * chain_speed_m_s(t);
}

double loading_speed_m_s(const TriaxialTest& t) {
  return t.protocol.strain_window * contact_strain_scale(t) * chain_speed_m_s(t) / t.protocol.window_crossings;
}

double triaxial_timestep_s(const TriaxialTest& t) {
  const double m_min = sphere_mass_kg(t.specimen.mean_radius_m * (1 - t.specimen.radius_spread), t.specimen.density_kg_m3);
  return t.numerics.timestep_fraction * std::numbers::pi * std::sqrt(0.5 * m_min / t.contact.normal_stiffness_n_per_m);
}

nlohmann::json to_json(const TriaxialTest& t) {
  const TriaxialSpecimen& s = t.specimen;
  const TriaxialContact& c = t.contact;
  const TriaxialProtocol& p = t.protocol;
  const TriaxialNumerics& n = t.numerics;
  return {{"apparatus", "triaxial_cell"},
          {"specimen",
           {{"particle_count", s.particle_count}, {"mean_radius_m", s.mean_radius_m}, {"radius_spread", s.radius_spread},
            {"density_kg_m3", s.density_kg_m3}, {"initial_solid_fraction", s.initial_solid_fraction}}},
          {"contact",
           {{"normal_stiffness_n_per_m", c.normal_stiffness_n_per_m}, {"stiffness_ratio", c.stiffness_ratio},
            {"friction", c.friction}, {"restitution", c.restitution}}},
          {"protocol",
           {{"confining_pressure_pa", p.confining_pressure_pa}, {"strain_window_start", p.strain_window_start}, {"strain_window", p.strain_window},
            {"loading_strain", p.loading_strain}, {"window_crossings", p.window_crossings}}},
          {"numerics",
           {{"timestep_fraction", n.timestep_fraction}, {"servo_speed", n.servo_speed}, {"servo_band", n.servo_band},
            {"compaction_speed_fraction", n.compaction_speed_fraction}, {"stress_tolerance", n.stress_tolerance},
            {"unbalanced_force_tolerance", n.unbalanced_force_tolerance}}},
          {"packing_seed", t.packing_seed}};
}

nlohmann::json to_json(const TriaxialResult& r) {
  const TriaxialSeries& s = r.loading;
  const TriaxialState& i = r.isotropic;
  return {{"particle_count", r.particle_count},
          {"timestep_s", r.timestep_s},
          {"compaction_steps", r.compaction_steps},
          {"loading_steps", r.loading_steps},
          {"isotropic",
           {{"volume_m3", i.volume_m3}, {"solid_fraction", i.solid_fraction}, {"contacts", i.contacts},
            {"coordination", i.coordination}, {"mean_radius_m", i.mean_radius_m},
            {"wall_stress_pa", i.wall_stress_pa}, {"contact_stress_pa", i.contact_stress_pa},
            {"unbalanced_force_ratio", i.unbalanced_force_ratio}}},
          {"loading",
           {{"axial_strain", s.axial_strain}, {"lateral_strain_x", s.lateral_strain_x},
            {"lateral_strain_y", s.lateral_strain_y}, {"axial_stress_pa", s.axial_stress_pa},
            {"lateral_stress_x_pa", s.lateral_stress_x_pa}, {"lateral_stress_y_pa", s.lateral_stress_y_pa}}},
          {"max_overlap_ratio", r.max_overlap_ratio},
          {"wall_time_s", r.wall_time_s}};
}

TriaxialResult triaxial_result_from_json(const nlohmann::json& j) {
  TriaxialResult r;
  r.particle_count = j.at("particle_count").get<std::size_t>();
  r.timestep_s = j.at("timestep_s").get<double>();
  r.compaction_steps = j.at("compaction_steps").get<std::size_t>();
  r.loading_steps = j.at("loading_steps").get<std::size_t>();
  const nlohmann::json& i = j.at("isotropic");
  TriaxialState& s = r.isotropic;
  s.volume_m3 = i.at("volume_m3").get<double>();
  s.solid_fraction = i.at("solid_fraction").get<double>();
  s.contacts = i.at("contacts").get<std::size_t>();
  s.coordination = i.at("coordination").get<double>();
  s.mean_radius_m = i.at("mean_radius_m").get<double>();
  for (int k = 0; k < 3; ++k) {
    s.wall_stress_pa[k] = i.at("wall_stress_pa").at(k).get<double>();
    s.contact_stress_pa[k] = i.at("contact_stress_pa").at(k).get<double>();
  }
  s.unbalanced_force_ratio = i.at("unbalanced_force_ratio").get<double>();
  const nlohmann::json& l = j.at("loading");
  TriaxialSeries& L = r.loading;
  L.axial_strain = l.at("axial_strain").get<std::vector<double>>();
  L.lateral_strain_x = l.at("lateral_strain_x").get<std::vector<double>>();
  L.lateral_strain_y = l.at("lateral_strain_y").get<std::vector<double>>();
  L.axial_stress_pa = l.at("axial_stress_pa").get<std::vector<double>>();
  L.lateral_stress_x_pa = l.at("lateral_stress_x_pa").get<std::vector<double>>();
  L.lateral_stress_y_pa = l.at("lateral_stress_y_pa").get<std::vector<double>>();
  r.max_overlap_ratio = j.at("max_overlap_ratio").get<double>();
  r.wall_time_s = j.at("wall_time_s").get<double>();
  return r;
}

}  // namespace graincal
