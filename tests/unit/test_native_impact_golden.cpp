// Golden single-contact cases (Chung & Ooi, Granular Matter 13:643-656, 2011): each file in
// tests/golden/impact/*.toml is one test. A file holds the inputs, [expected] values with
// relative [tolerance]s (justified in the file), and optional [lower_bound]/[upper_bound].
// Adding a case is adding a file.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <numbers>
#include <string>

#include <toml++/toml.h>

#include "native/impact.hpp"

using namespace graincal;
using namespace graincal::native;

namespace {

const std::filesystem::path golden_dir = std::filesystem::path(GRAINCAL_SOURCE_DIR) / "tests" / "golden" / "impact";

std::vector<std::string> case_names() {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(golden_dir))
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

double need(const toml::table& t, const char* key) {
  const auto v = t[key].value<double>();
  if (!v) throw std::runtime_error(std::string("missing number: ") + key);
  return *v;
}

Vec3 vec(const toml::table& t, const char* key) {
  const toml::array* a = t[key].as_array();
  if (!a) return {};
  if (a->size() != 3) throw std::runtime_error(std::string(key) + " needs 3 numbers");
  return {a->get(0)->value<double>().value(), a->get(1)->value<double>().value(),
          a->get(2)->value<double>().value()};
}

ElasticMaterial material(const toml::table& t) {
  const double e = need(t, "youngs_modulus_pa"), nu = need(t, "poisson_ratio");
  return {"golden", e / (2 * (1 + nu)), nu, t["density_kg_m3"].value_or(1.0)};
}

ImpactSphere sphere(const toml::table& t) {
  return {need(t, "radius_m"), material(t), vec(t, "velocity_m_s"), vec(t, "angular_velocity_rad_s")};
}

ImpactCase load_case(const toml::table& doc) {
  ImpactCase c;
  c.sphere = sphere(*doc["sphere"].as_table());
  if (const toml::table* o = doc["other"].as_table()) c.other = sphere(*o);
  if (const toml::table* w = doc["wall"].as_table()) c.wall = material(*w);
  const toml::table& p = *doc["pair"].as_table();
  c.pair = {need(p, "restitution"), p["static_friction"].value_or(0.0), p["rolling_friction"].value_or(0.0)};
  if (const toml::table* r = doc["run"].as_table()) {
    c.gravity_m_s2 = (*r)["gravity_m_s2"].value_or(0.0);
    c.duration_s = (*r)["duration_s"].value_or(0.0);
    c.timestep_s = (*r)["timestep_s"].value_or(0.0);
    c.steps_per_contact = (*r)["steps_per_contact"].value_or(2000);
    c.start_at_static_overlap = (*r)["start_at_static_overlap"].value_or(false);
  }
  return c;
}

// Every quantity a golden file may name, measured from one run.
std::map<std::string, double> measure(const ImpactCase& c, const ImpactResult& r) {
  const Vec3 v0 = c.sphere.velocity_m_s - (c.other ? c.other->velocity_m_s : Vec3{});
  const Vec3 v1 = r.velocity_m_s - (c.other ? r.other_velocity_m_s : Vec3{});
  const double vt0 = std::hypot(v0.x, v0.y), vt1 = std::hypot(v1.x, v1.y);
  std::map<std::string, double> m;
  m["contact_duration_s"] = r.contact_duration_s;
  m["max_overlap_m"] = r.max_overlap_m;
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

class ImpactGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(ImpactGolden, MatchesReference) {
  const toml::table doc = toml::parse_file((golden_dir / (GetParam() + ".toml")).string());
  const ImpactCase c = load_case(doc);
  const ImpactResult r = simulate_impact(c);
  const auto measured = measure(c, r);
  auto value = [&](const std::string& key) {
    const auto it = measured.find(key);
    if (it == measured.end()) throw std::runtime_error("unknown quantity in golden file: " + key);
    return it->second;
  };
  const toml::table* expected = doc["expected"].as_table();
  const toml::table* tolerance = doc["tolerance"].as_table();
  int checks = 0;
  if (expected) {
    for (const auto& [key, node] : *expected) {
      const std::string k(key.str());
      const double want = node.value<double>().value();
      const auto tol = tolerance ? (*tolerance)[k].value<double>() : std::nullopt;
      ASSERT_TRUE(tol) << "no tolerance for " << k;
      const double got = value(k);
      const double rel = std::fabs(got - want) / std::fabs(want);
      std::printf("    %-32s measured %.6g  expected %.6g  rel.error %.2e (tol %.1e)\n", k.c_str(),
                  got, want, rel, *tol);
      EXPECT_LE(rel, *tol) << k << ": measured " << got << ", expected " << want;
      ++checks;
    }
  }
  for (const auto& [table, sign] : {std::pair{"lower_bound", 1.0}, std::pair{"upper_bound", -1.0}}) {
    if (const toml::table* b = doc[table].as_table())
      for (const auto& [key, node] : *b) {
        const std::string k(key.str());
        const double bound = node.value<double>().value(), got = value(k);
        std::printf("    %-32s measured %.6g  %s %.6g\n", k.c_str(), got, table, bound);
        EXPECT_GE(sign * (got - bound), 0.0) << k << " = " << got << " violates " << table << " " << bound;
        ++checks;
      }
  }
  EXPECT_GT(checks, 0) << "a golden file must check something";
}

INSTANTIATE_TEST_SUITE_P(Golden, ImpactGolden, ::testing::ValuesIn(case_names()),
                         [](const auto& case_info) { return case_info.param; });

}  // namespace
