#include "verify/impact_golden.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <toml++/toml.h>

namespace graincal::verify {
namespace {

double need(const toml::table& t, const char* key) {
  const auto v = t[key].value<double>();
  if (!v) throw std::runtime_error(std::string("missing number: ") + key);
  return *v;
}

Vec3 vec(const toml::table& t, const char* key) {
  const toml::array* a = t[key].as_array();
  if (!a) return {};
  if (a->size() != 3) throw std::runtime_error(std::string(key) + " needs 3 numbers");
  return {a->get(0)->value<double>().value(), a->get(1)->value<double>().value(), a->get(2)->value<double>().value()};
}

ElasticMaterial material(const toml::table& t) {
  const double e = need(t, "youngs_modulus_pa"), nu = need(t, "poisson_ratio");
  return {"golden", e / (2 * (1 + nu)), nu, t["density_kg_m3"].value_or(1.0)};
}

ImpactSphere sphere(const toml::table& t) {
  return {need(t, "radius_m"), material(t), vec(t, "velocity_m_s"), vec(t, "angular_velocity_rad_s")};
}

std::map<std::string, double> numbers(const toml::table* t) {
  std::map<std::string, double> out;
  if (t)
    for (const auto& [key, node] : *t) out[std::string(key.str())] = node.value<double>().value();
  return out;
}

}  // namespace

std::filesystem::path golden_impact_dir() {
  return std::filesystem::path(GRAINCAL_SOURCE_DIR) / "tests" / "golden" / "impact";
}

std::vector<std::string> golden_impact_cases() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(golden_impact_dir()))
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

GoldenCase load_golden_case(const std::filesystem::path& file) {
  const toml::table doc = toml::parse_file(file.string());
  GoldenCase gc;
  gc.name = file.stem().string();
  gc.description = doc["description"].value_or(std::string{});
  ImpactCase& c = gc.input;
  const toml::table* s = doc["sphere"].as_table();
  const toml::table* p = doc["pair"].as_table();
  if (!s || !p) throw std::runtime_error(file.string() + ": needs [sphere] and [pair]");
  c.sphere = sphere(*s);
  if (const toml::table* o = doc["other"].as_table()) c.other = sphere(*o);
  if (const toml::table* w = doc["wall"].as_table()) c.wall = material(*w);
  c.pair = {need(*p, "restitution"), (*p)["static_friction"].value_or(0.0), (*p)["rolling_friction"].value_or(0.0)};
  c.plasticity_ratio = (*p)["eepa_lambda_p"].value_or(0.0);
  c.cohesion_energy_density_j_m3 = (*p)["cohesion_energy_density_j_m3"].value_or(0.0);
  c.linear_normal_stiffness_n_per_m = (*p)["linear_normal_stiffness_n_m"].value_or(0.0);
  c.linear_tangential_stiffness_n_per_m = (*p)["linear_tangential_stiffness_n_m"].value_or(0.0);
  if (const toml::table* r = doc["run"].as_table()) {
    c.gravity_m_s2 = (*r)["gravity_m_s2"].value_or(0.0);
    c.duration_s = (*r)["duration_s"].value_or(0.0);
    c.timestep_s = (*r)["timestep_s"].value_or(0.0);
    c.steps_per_contact = (*r)["steps_per_contact"].value_or(2000);
    c.start_at_static_overlap = (*r)["start_at_static_overlap"].value_or(false);
    c.start_gap_m = (*r)["start_gap_m"].value_or(0.0);
  }
  gc.expected = numbers(doc["expected"].as_table());
  gc.tolerance = numbers(doc["tolerance"].as_table());
  gc.lower_bound = numbers(doc["lower_bound"].as_table());
  gc.upper_bound = numbers(doc["upper_bound"].as_table());
  return gc;
}

std::map<std::string, double> measure_impact(const ImpactCase& c, const ImpactResult& r) {
  const Vec3 v0 = c.sphere.velocity_m_s - (c.other ? c.other->velocity_m_s : Vec3{});
  const Vec3 v1 = r.velocity_m_s - (c.other ? r.other_velocity_m_s : Vec3{});
  const double vt0 = std::hypot(v0.x, v0.y), vt1 = std::hypot(v1.x, v1.y);
  std::map<std::string, double> m;
  m["contact_duration_s"] = r.contact_duration_s;
  m["max_overlap_m"] = r.max_overlap_m;
  m["final_overlap_m"] = r.final_overlap_m;
  m["restitution"] = -v1.z / v0.z;
  m["tangential_restitution"] = vt0 > 0 ? v1.x / v0.x : 0;
  m["rebound_angle_deg"] = std::atan2(vt1, v1.z) * 180 / std::numbers::pi;
  m["angular_velocity_y_rad_s"] = r.angular_velocity_rad_s.y;
  m["friction_impulse_ratio"] =
      c.pair.static_friction > 0 ? r.tangential_impulse_n_s / (c.pair.static_friction * r.normal_impulse_n_s) : 0;
  m["final_velocity_x_m_s"] = r.velocity_m_s.x;
  m["final_angular_velocity_y_rad_s"] = r.angular_velocity_rad_s.y;
  m["separated"] = r.separated ? 1 : 0;
  return m;
}

std::vector<GoldenCheck> check_golden(const GoldenCase& gc, const std::map<std::string, double>& measured) {
  const auto value = [&](const std::string& key) {
    const auto it = measured.find(key);
    if (it == measured.end()) throw std::runtime_error(gc.name + ": unknown quantity " + key);
    return it->second;
  };
  std::vector<GoldenCheck> out;
  for (const auto& [k, want] : gc.expected) {
    const auto tol = gc.tolerance.find(k);
    if (tol == gc.tolerance.end()) throw std::runtime_error(gc.name + ": no tolerance for " + k);
    const double got = value(k);
    const double rel = std::fabs(got - want) / std::fabs(want);
    out.push_back({k, "expected", got, want, rel, tol->second, rel <= tol->second});
  }
  for (const auto& [k, bound] : gc.lower_bound) out.push_back({k, "lower_bound", value(k), bound, 0, 0, value(k) >= bound});
  for (const auto& [k, bound] : gc.upper_bound) out.push_back({k, "upper_bound", value(k), bound, 0, 0, value(k) <= bound});
  return out;
}

std::vector<EngineDifference> compare_engines(const GoldenCase& gc, const std::map<std::string, double>& a,
                                              const std::map<std::string, double>& b) {
  std::vector<std::string> keys;
  for (const auto* table : {&gc.expected, &gc.lower_bound, &gc.upper_bound})
    for (const auto& entry : *table)
      if (std::find(keys.begin(), keys.end(), entry.first) == keys.end()) keys.push_back(entry.first);
  std::vector<EngineDifference> out;
  for (const std::string& k : keys) {
    const double va = a.at(k), vb = b.at(k);
    const auto e = gc.expected.find(k);
    const double ref = e != gc.expected.end() ? std::fabs(e->second) : std::fabs(vb);
    const double rel = ref > 0 ? std::fabs(va - vb) / ref : std::fabs(va - vb);
    out.push_back({k, va, vb, rel, rel <= kEngineAgreement});
  }
  return out;
}

}  // namespace graincal::verify
