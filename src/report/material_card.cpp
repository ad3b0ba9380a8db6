// The calibrated material as a material file and as a LIGGGHTS include.
#include "report/material_card.hpp"

#include <cmath>
#include <ctime>
#include <stdexcept>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/parameter_space.hpp"
#include "core/version.hpp"
#include "liggghts/deck_writer.hpp"

namespace graincal {
namespace {

// The shortest text that reads back to the same double, always a TOML float ("11000000.0").
std::string toml_number(double value, const std::string& field) {
  if (!std::isfinite(value)) throw ConfigError(fmt::format("material field '{}': {} is not a finite number", field, value));
  std::string text = fmt::format("{}", value);
  if (text.find_first_of(".e") == std::string::npos) text += ".0";
  return text;
}

// The body of a TOML basic string; keep_newlines for a multi-line one ("""...""").
std::string toml_escaped(const std::string& text, bool keep_newlines) {
  std::string out;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '\\') out += "\\\\";
    else if (c == '"') out += "\\\"";
    else if (c == '\n') out += keep_newlines ? "\n" : "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f) out += fmt::format("\\u{:04X}", c);
    else out += ch;
  }
  return out;
}

// Text for a comment line (TOML or LIGGGHTS): control characters become spaces.
std::string one_line(const std::string& text) {
  std::string out;
  for (const char ch : text) out += static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f ? ' ' : ch;
  return out;
}

std::vector<double> fitted_values(const CalibrationJob& job, const CalibrationResult& r) {
  std::vector<double> physical;
  for (const auto& p : r.parameters) physical.push_back(p.value);
  if (physical.size() != job.free.size())
    throw std::invalid_argument(fmt::format("the result has {} parameter(s), the job {} [[free]]", physical.size(),
                                            job.free.size()));
  return physical;
}

std::string interval(const ParameterEstimate& p) { return fmt::format("[{}, {}]", p.lower_95, p.upper_95); }

// "fitted <name>: 95 % [lo, hi]", then whether it ended at a bound or was not pinned.
std::string estimate_comment(const ParameterEstimate& p) {
  std::string text = fmt::format("fitted {}: 95 % {}", p.name, interval(p));
  if (p.at_bound) text += "; AT A BOUND of its search range";
  if (!p.identifiable) {
    text += "; NOT PINNED: " + p.reason;
    if (!p.suggestion.empty()) text += "; suggested test: " + p.suggestion;
  }
  return text;
}

// The fitted parameters' targets that are no material field, each as "<name> = <value> ... sets <target>".
std::vector<std::string> scenario_targets(const CalibrationJob& job, const CalibrationResult& r) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < job.free.size(); ++k)
    for (const auto& target : job.free[k].targets)
      if (!is_material_target(target))
        out.push_back(fmt::format("{} = {} {} sets {} ({})", r.parameters[k].name, r.parameters[k].value,
                                  interval(r.parameters[k]), target, target_unit(target)));
  return out;
}

}  // namespace

std::string material_toml(const MaterialSet& m, const std::vector<std::string>& comments,
                          const std::map<std::string, std::string>& field_comments) {
  std::string out;
  for (const auto& c : comments) out += c.empty() ? "#\n" : "# " + one_line(c) + "\n";
  out += fmt::format("name = \"{}\"\n", toml_escaped(m.name, false));
  // The newline after the opening quotes is not part of the string.
  out += fmt::format("source = \"\"\"\n{}\"\"\"\n", toml_escaped(m.source, true));
  const auto field = [&](const std::string& table, const std::string& key, double value) {
    const std::string target = table + "." + key;
    out += fmt::format("{} = {}", key, toml_number(value, target));
    if (const auto c = field_comments.find(target); c != field_comments.end()) out += "  # " + one_line(c->second);
    out += "\n";
  };
  const auto elastic = [&](const std::string& table, const ElasticMaterial& e) {
    out += fmt::format("\n[{}]\n", table);
    if (!e.name.empty()) out += fmt::format("name = \"{}\"\n", toml_escaped(e.name, false));
    field(table, "shear_modulus_pa", e.shear_modulus_pa);
    field(table, "poisson_ratio", e.poisson_ratio);
    field(table, "density_kg_m3", e.density_kg_m3);
  };
  const auto pair = [&](const std::string& table, const PairProperties& p) {
    out += fmt::format("\n[{}]\n", table);
    field(table, "restitution", p.restitution);
    field(table, "static_friction", p.static_friction);
    field(table, "rolling_friction", p.rolling_friction);
  };
  elastic("particle", m.particle);
  elastic("wall", m.wall);
  pair("particle_particle", m.particle_particle);
  pair("particle_wall", m.particle_wall);
  return out;
}

MaterialSet calibrated_material(const CalibrationJob& job, const CalibrationResult& r) {
  if (job.tests.empty()) throw std::invalid_argument("a job without tests has no material");
  return ParameterSpace(job.free).apply(job.tests.front().scenario, fitted_values(job, r)).material;
}

std::string calibration_provenance(const CalibrationJob& job, const CalibrationResult& r, const std::string& utc_time) {
  std::string tests, fitted;
  for (const auto& t : job.tests)
    tests += fmt::format("{}{} ({}{})", tests.empty() ? "" : ", ", t.name, t.measured_is_synthetic ? "synthetic " : "",
                         provenance_path(t.measurement_path));
  for (const auto& p : r.parameters)
    fitted += fmt::format("{}{} = {} {}{}", fitted.empty() ? "" : ", ", p.name, p.value, interval(p),
                          p.identifiable ? "" : " (not pinned)");
  return fmt::format("Calibrated by graincal {} ({}) from job {} ({}), tests {}, on {}; fitted: {}.", graincal_version(),
                     graincal_git_commit(), provenance_path(job.source_path), job.name, tests, utc_time,
                     fitted);
}

std::string material_card_toml(const CalibrationJob& job, const CalibrationResult& r, const std::string& utc_time) {
  MaterialSet m = calibrated_material(job, r);
  const std::string provenance = calibration_provenance(job, r, utc_time);
  m.source = m.source.empty() ? provenance : m.source + "\n" + provenance;
  std::vector<std::string> comments = {
      fmt::format("The material '{}' calibrated by `calib fit` from job '{}' on {}.", m.name, job.name, utc_time),
      "A fitted field carries its 95 % interval in the comment on its line; the source says where every number comes from.",
      fmt::format("Use it as it is: material = \"{}\" in a scenario or job.", kMaterialCardFile)};
  for (const auto& s : scenario_targets(job, r))
    comments.push_back("Not in this file (a setting of the scenario, not of the material): " + s);
  std::map<std::string, std::string> field_comments;
  for (std::size_t k = 0; k < job.free.size(); ++k)
    for (const auto& target : job.free[k].targets)
      if (is_material_target(target)) {
        auto& c = field_comments[target];
        c += (c.empty() ? "" : "; ") + estimate_comment(r.parameters[k]);
      }
  return material_toml(m, comments, field_comments);
}

std::string material_card_liggghts(const CalibrationJob& job, const CalibrationResult& r, const std::string& utc_time) {
  const MaterialSet m = calibrated_material(job, r);
  const std::string model = liggghts::elastic_contact_model();
  std::string out;
  out += fmt::format("# The contact properties of '{}' calibrated by graincal from job '{}' on {}.\n", one_line(m.name),
                     one_line(job.name), utc_time);
  out += fmt::format("# The values with their 95 % intervals and provenance: {}.\n", kMaterialCardFile);
  out += "# Atom type 1 is the grain, type 2 the wall: the deck must have 2 atom types (create_box 2 ...)\n";
  out += "# and `hard_particles yes` (LIGGGHTS refuses a Young's modulus above 1e9 Pa without it; steel has one).\n";
  out += "# It defines the fixes m1 to m5. After `include` of this file:\n";
  out += fmt::format("#   pair_style gran {}\n", model);
  out += "#   pair_coeff * *\n";
  out += "# and every wall with the same model and type 2, e.g.\n";
  out += fmt::format("#   fix base all wall/gran {} primitive type 2 zplane 0.0\n", model);
  for (const auto& s : scenario_targets(job, r))
    out += "# Not included (a setting of the scenario, not of the contact material): " + one_line(s) + "\n";
  out += liggghts::material_property_lines(m);
  return out;
}

std::string provenance_path(const std::filesystem::path& path) {
  return std::filesystem::absolute(path).lexically_normal().string();
}

std::string utc_time_now() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

}  // namespace graincal
