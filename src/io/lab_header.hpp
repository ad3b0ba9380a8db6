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
  bool from_curves;  // a required field `calib init` can read off the lot's curves (fill_from_curves)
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
// With curves_may_give, a required field that protocol_of_curve reads off this export's curve
// may be absent (fill_from_curves then gives it for the whole lot).
LabHeader read_lab_header(const InstronData& data, bool curves_may_give = false);

// What a test's curve says of the protocol that ran it, for exports whose header does not say:
// the test speed (the least-squares rate of travel while the load rises from 20 to 80 % of its
// peak), and, once the curve has come down below half its peak, the peak load (the load limit)
// and the last load (the unload end). Each is empty where the curve does not show it.
struct CurveProtocol {
  std::optional<double> test_speed_m_s, peak_load_n, end_load_n;
};
CurveProtocol protocol_of_curve(const Curve& curve);

// For each from_curves field that no header of the lot gives (check_same_lot has seen that all
// give it or none): the lot's value from its curves, the same in every header: the median test
// speed, the lowest peak as the load limit (the limit the machine stopped at, the others
// overshot it by a sample), the highest last load as the unload end. Returns a note per field
// filled, for the job's reader.
inline constexpr const char* kFromCurvesLabel = "the curves";
std::vector<std::string> fill_from_curves(std::vector<LabHeader>& headers, const std::vector<Curve>& curves);

// The specimens of one lot must share apparatus and protocol: every field but the fill mass
// agrees within 1e-6 relative, and an optional field is given by all or none. Throws
// ConfigError "<file>:<line>: field '<key>': <value> differs from <value> in <first file>:<line>
// ...", or names the file that lacks a field the first one gives.
void check_same_lot(const std::vector<LabHeader>& headers);

}  // namespace graincal
