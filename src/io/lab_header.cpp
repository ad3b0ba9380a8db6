#include "io/lab_header.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/error.hpp"
#include "io/units.hpp"

namespace graincal {
namespace {

std::string normalised(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (std::isspace(u)) {
      if (!out.empty() && out.back() != ' ') out += ' ';
    } else {
      out += static_cast<char>(std::tolower(u));
    }
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// Line 0: a line from the command line (add_command_line_header), named by its text.
[[noreturn]] void fail_at(const std::filesystem::path& file, std::size_t line, const std::string& key,
                          const std::string& problem, const std::string& value = "") {
  if (line == 0) throw ConfigError(fmt::format("{}: --header '{}={}': {}", file.string(), key, value, problem));
  throw ConfigError(fmt::format("{}:{}: field '{}': {}", file.string(), line, key, problem));
}

// The value of a header line in SI: the unit from the key's "(unit)" or after the number.
HeaderQuantity read_quantity(const InstronData& data, std::size_t entry, const LabHeaderField& field) {
  const auto& [key, raw] = data.header[entry];
  const std::size_t line = data.header_line_numbers[entry];
  std::string value = raw;
  if (data.decimal_comma) std::replace(value.begin(), value.end(), ',', '.');
  const std::string unit = split_name_unit(key).second;
  // Exports vary the case of units ("KN", "mm/Min"); a unit in the key applies to the number.
  const std::optional<double> factor = unit.empty() ? std::optional<double>(1.0) : unit_to_si_any_case(unit, field.si_unit);
  const auto number = factor ? parse_quantity(unit.empty() ? value : value + " " + field.si_unit, field.si_unit)
                             : parse_quantity(value + " " + unit, field.si_unit);  // says what is wrong with the unit
  if (!number) fail_at(data.path, line, key, number.error(), raw);
  return {*number * *factor, key, raw, line};
}

}  // namespace

const std::vector<LabHeaderField>& lab_header_fields() {
  static const std::vector<LabHeaderField> fields = {
      {&LabHeader::diameter_m, "specimen diameter", "m", "\"Specimen diameter (mm)\",\"100\"", "--header \"Specimen diameter=100 mm\"",
       {"specimen diameter", "diameter", "cylinder diameter", "sample diameter", "inner diameter"}, true, false},
      {&LabHeader::cylinder_height_m, "cylinder height", "m", "\"Cylinder height (mm)\",\"80\"", "--header \"Cylinder height=80 mm\"",
       {"cylinder height", "container height", "cell height"}, false, false},
      {&LabHeader::fill_height_m, "fill height", "m", "\"Fill height (mm)\",\"80\"", "--header \"Fill height=80 mm\"",
       {"fill height", "specimen height", "sample height", "bed height", "initial height"}, true, false},
      {&LabHeader::fill_mass_kg, "fill mass", "kg", "\"Fill mass (g)\",\"262.4\"", "--fill-mass with one mass per export, such as --fill-mass \"262.4 g\" \"260.1 g\"",
       {"fill mass", "specimen mass", "sample mass", "mass", "specimen weight", "sample weight", "weight"}, true, false},
      {&LabHeader::preload_force_n, "preload", "N", "\"Preload (N)\",\"20\"", "--header \"Preload=20 N\"",
       {"preload", "pre-load", "preload force", "preload value"}, true, false},
      {&LabHeader::preload_speed_m_s, "preload speed", "m/s", "\"Preload speed (mm/min)\",\"10\"", "--header \"Preload speed=10 mm/min\"",
       {"preload speed", "pre-load speed", "preload rate", "pre-load rate"}, false, false},
      {&LabHeader::test_speed_m_s, "test speed", "m/s", "\"Test speed (mm/min)\",\"10\"", "--header \"Test speed=10 mm/min\"",
       {"test speed", "test rate", "crosshead speed", "rate", "rate 1", "loading rate", "loading speed"}, true, true},
      {&LabHeader::unloading_speed_m_s, "unloading speed", "m/s", "\"Unload speed (mm/min)\",\"10\"", "--header \"Unload speed=10 mm/min\"",
       {"unload speed", "unloading speed", "return speed", "unload rate", "unloading rate"}, false, false},
      {&LabHeader::load_limit_n, "load limit", "N", "\"Load limit (N)\",\"800\"", "--header \"Load limit=800 N\"",
       {"load limit", "maximum load", "max load", "target load", "end of test load", "peak load limit"}, true, true},
      {&LabHeader::unload_end_n, "unload end", "N", "\"Unload end (N)\",\"5\"", "--header \"Unload end=5 N\"",
       {"unload end", "unloading end", "unload limit", "unload end load", "return load", "end load"}, true, true},
      {&LabHeader::sample_rate_hz, "sample rate", "Hz", "\"Sample rate (Hz)\",\"500\"", "--header \"Sample rate=500 Hz\"",
       {"sample rate", "data rate", "sampling rate", "acquisition rate"}, false, false},
  };
  return fields;
}

void add_command_line_header(InstronData& data, const std::vector<std::string>& key_values) {
  for (const std::string& line : key_values) {
    const auto equals = line.find('=');
    const auto trim = [](std::string_view text) {
      const auto first = text.find_first_not_of(" \t");
      return first == std::string_view::npos ? std::string() : std::string(text.substr(first, text.find_last_not_of(" \t") - first + 1));
    };
    const std::string key = equals == std::string::npos ? std::string() : trim(std::string_view(line).substr(0, equals));
    if (key.empty()) throw ConfigError(fmt::format("--header '{}': expected KEY=VALUE, such as \"Fill height=80 mm\"", line));
    data.header.emplace_back(key, trim(std::string_view(line).substr(equals + 1)));
    data.header_line_numbers.push_back(0);
  }
}

namespace {

// The curve's value of a from_curves field.
std::optional<double> curve_value(const CurveProtocol& c, const LabHeaderField& field) {
  if (field.member == &LabHeader::test_speed_m_s) return c.test_speed_m_s;
  if (field.member == &LabHeader::load_limit_n) return c.peak_load_n;
  if (field.member == &LabHeader::unload_end_n) return c.end_load_n;
  return std::nullopt;
}

}  // namespace

CurveProtocol protocol_of_curve(const Curve& curve) {
  CurveProtocol p;
  const std::size_t n = curve.size();
  if (n < 3 || curve.time_s.size() != n || curve.force_n.size() != n) return p;
  const std::size_t peak = static_cast<std::size_t>(std::max_element(curve.force_n.begin(), curve.force_n.end()) - curve.force_n.begin());
  const double peak_n = curve.force_n[peak];
  if (!(peak_n > 0)) return p;
  // The loading between 20 and 80 % of the peak, after the last sample below 20 %: the seating before it
  // runs at the preload speed.
  std::size_t from = 0;
  for (std::size_t i = 0; i < peak; ++i)
    if (curve.force_n[i] < 0.2 * peak_n) from = i + 1;
  double st = 0, sx = 0, stt = 0, stx = 0, count = 0;
  for (std::size_t i = from; i < peak && curve.force_n[i] <= 0.8 * peak_n; ++i) {
    const double t = curve.time_s[i], x = curve.displacement_m[i];
    st += t, sx += x, stt += t * t, stx += t * x, count += 1;
  }
  const double spread = count * stt - st * st;
  if (count >= 3 && spread > 0) {
    const double slope = (count * stx - st * sx) / spread;
    if (slope > 0) p.test_speed_m_s = slope;
  }
  // A test that came down after its peak stopped loading at its limit.
  if (peak + 1 < n && curve.force_n.back() < 0.5 * peak_n) {
    p.peak_load_n = peak_n;
    p.end_load_n = std::max(0.0, curve.force_n.back());
  }
  return p;
}

std::vector<std::string> fill_from_curves(std::vector<LabHeader>& headers, const std::vector<Curve>& curves) {
  std::vector<std::string> notes;
  if (headers.empty() || headers.size() != curves.size()) return notes;
  std::vector<CurveProtocol> protocols;
  for (const Curve& c : curves) protocols.push_back(protocol_of_curve(c));
  for (const LabHeaderField& field : lab_header_fields()) {
    if (!field.from_curves || headers.front().*field.member) continue;
    std::vector<double> values;
    for (const CurveProtocol& p : protocols)
      if (const auto v = curve_value(p, field)) values.push_back(*v);
    if (values.size() != curves.size()) continue;  // read_lab_header has asked for it
    std::sort(values.begin(), values.end());
    double value = values[values.size() / 2];
    std::string how;
    if (field.member == &LabHeader::test_speed_m_s) {
      if (values.size() % 2 == 0) value = 0.5 * (values[values.size() / 2 - 1] + values[values.size() / 2]);
      how = fmt::format("{:.4g} mm/min, the median of the specimens' rates of travel while the load rose from 20 to 80 % "
                        "of its peak ({:.4g} to {:.4g} mm/min)",
                        value * 6e4, values.front() * 6e4, values.back() * 6e4);
    } else if (field.member == &LabHeader::load_limit_n) {
      value = values.front();
      how = fmt::format("{:.5g} N, the lowest peak load of the lot's {} (the highest {:.5g} N: the machine stops a sample "
                        "past its limit, and the load's noise adds to the highest sample)",
                        value, values.size() == 1 ? "one test" : fmt::format("{} tests", values.size()), values.back());
    } else {
      value = values.back();
      how = fmt::format("{:.4g} N, the highest last load of the lot's unloading", value);
    }
    for (LabHeader& h : headers) h.*field.member = HeaderQuantity{value, kFromCurvesLabel, fmt::format("{:.6g}", value), 0};
    notes.push_back(fmt::format("the exports give no {}: the job takes {}; if the lab's method says otherwise, {}", field.name,
                                how, field.command_line));
  }
  return notes;
}

LabHeader read_lab_header(const InstronData& data, bool curves_may_give) {
  LabHeader header;
  header.file = data.path;
  for (std::size_t entry = 0; entry < data.header.size(); ++entry) {
    const std::string name = normalised(split_name_unit(data.header[entry].first).first);
    for (const LabHeaderField& field : lab_header_fields()) {
      if (std::find(field.spellings.begin(), field.spellings.end(), name) == field.spellings.end()) continue;
      auto& slot = header.*field.member;
      if (slot)
        fail_at(data.path, data.header_line_numbers[entry], data.header[entry].first,
                fmt::format("a second {} (the first is '{}' on line {})", field.name, slot->label, slot->line),
                data.header[entry].second);
      slot = read_quantity(data, entry, field);
    }
  }
  // Every missing field in one message: a bare raw-data export lacks most of them.
  std::vector<const LabHeaderField*> missing;
  const CurveProtocol curve = curves_may_give ? protocol_of_curve(data.curve) : CurveProtocol{};
  for (const LabHeaderField& field : lab_header_fields())
    if (field.required && !(header.*field.member) && !(field.from_curves && curve_value(curve, field))) missing.push_back(&field);
  if (missing.size() == 1)
    throw ConfigError(fmt::format("{}: the header gives no {} (a line such as {} above the column names, or {})",
                                  data.path.string(), missing[0]->name, missing[0]->example, missing[0]->command_line));
  if (!missing.empty()) {
    std::vector<std::string> names, lines;
    for (const LabHeaderField* field : missing) {
      names.push_back(field->name);
      lines.push_back(field->command_line);
    }
    throw ConfigError(fmt::format("{}: the header gives no {} (lines such as {} above the column names, or: {})",
                                  data.path.string(), fmt::join(names, ", "), missing[0]->example, fmt::join(lines, "; ")));
  }
  return header;
}

void check_same_lot(const std::vector<LabHeader>& headers) {
  if (headers.empty()) return;
  const LabHeader& first = headers.front();
  for (const LabHeader& other : headers)
    for (const LabHeaderField& field : lab_header_fields()) {
      if (field.member == &LabHeader::fill_mass_kg) continue;  // each specimen has its own
      const auto& a = first.*field.member;
      const auto& b = other.*field.member;
      if (a && !b)
        throw ConfigError(fmt::format("{}: the header gives no {}, which {}:{} gives ('{}'); the specimens of one lot "
                                      "share apparatus and protocol",
                                      other.file.string(), field.name, first.file.string(), a->line, a->label));
      if (!a && b)
        fail_at(other.file, b->line, b->label,
                fmt::format("{} gives no {}; the specimens of one lot share apparatus and protocol",
                            first.file.string(), field.name));
      if (a && b && std::abs(a->value_si - b->value_si) > 1e-6 * std::abs(a->value_si))
        fail_at(other.file, b->line, b->label,
                fmt::format("{} differs from {} in {}:{} ('{}'); the specimens of one lot share apparatus and protocol: "
                            "make one job per lot",
                            b->text, a->text, first.file.string(), a->line, a->label));
    }
}

}  // namespace graincal
