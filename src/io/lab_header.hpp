#pragma once
// What a Bluehill export's header says about its specimen and test: lines such as
// "Specimen diameter (mm)","100" or "Test speed","10 mm/min" above the column names. The
// common spellings and units are recognised (lab_header_fields() lists them); values convert
// to SI through io/units.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "io/instron.hpp"

namespace graincal {

// One quantity as the header gives it.
struct HeaderQuantity {
  double value_si = 0;
  std::string label;  // the header key as written, for messages: "Preload (N)"
  std::string text;   // the value as written: "20"
  std::size_t line = 0;
};

struct LabHeader {
  std::filesystem::path file;
  std::optional<HeaderQuantity> diameter_m, cylinder_height_m, fill_height_m, fill_mass_kg, preload_force_n,
      preload_speed_m_s, test_speed_m_s, unloading_speed_m_s, load_limit_n, unload_end_n, sample_rate_hz;
};

// A header field graincal reads: its name for people, its SI unit, the key spellings it
// accepts (compared without case and without the "(unit)"), and whether a job needs it.
struct LabHeaderField {
  std::optional<HeaderQuantity> LabHeader::*member;
  const char* name;     // "fill mass"
  const char* si_unit;  // "kg"
  const char* example;  // "\"Fill mass (g)\",\"262.4\""
  const char* command_line;  // how `calib init` takes it instead: "--header \"Fill height=80 mm\""
  std::vector<std::string> spellings;
  bool required;
};
const std::vector<LabHeaderField>& lab_header_fields();

// Adds header lines given on the command line ("KEY=VALUE", such as "Fill height=80 mm") to
// `data`'s header, after its own lines and with line number 0, as if the export had them: a
// line the export gives too is then "a second" one. Throws ConfigError "--header '<text>':
// expected KEY=VALUE, such as \"Fill height=80 mm\"" for a line without '=' or without a key.
void add_command_line_header(InstronData& data, const std::vector<std::string>& key_values);

// Reads the recognised header lines of one export. Throws ConfigError
// "<file>:<line>: field '<key>': <problem>" for a value it cannot read or a unit that is not
// one of the field's ("<file>: --header '<key>=<value>': <problem>" for a command-line line),
// and "<file>: the header gives no <name> (a line such as <example>)" for
// a required field that is absent. Unrecognised header lines are left alone.
LabHeader read_lab_header(const InstronData& data);

// The specimens of one lot must share apparatus and protocol: every field but the fill mass
// agrees within 1e-6 relative, and an optional field is given by all or none. Throws
// ConfigError "<file>:<line>: field '<key>': <value> differs from <value> in <first file>:<line>
// ...", or names the file that lacks a field the first one gives.
void check_same_lot(const std::vector<LabHeader>& headers);

}  // namespace graincal
