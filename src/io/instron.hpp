#pragma once
// Instron Bluehill CSV exports: reader, writer, and Instron-like measurement noise.
//
// Units are converted at this edge: inside graincal time is in s, displacement in m, force in N.
// Compression is positive: Bluehill may record compression as negative extension and load; the
// reader then flips the sign of each that needs it (see read_instron_csv).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/curve.hpp"

namespace graincal {

using HeaderLines = std::vector<std::pair<std::string, std::string>>;

struct InstronData {
  std::filesystem::path path;
  HeaderLines header;  // the key,value lines above the column names, in file order
  std::vector<std::size_t> header_line_numbers;  // 1-based, one per header entry
  bool decimal_comma = false;  // ';' or tab delimited: a ',' in a number is a decimal comma
  Curve curve;         // SI, positive in compression
  bool synthetic = false;  // the header says the data are synthetic, not measured
};

// Reads a Bluehill export: header block of key,value lines, a column-name line with a time, a
// travel and a force column (each found by a word of its name: Time; Extension, Position,
// Displacement, Travel, Crosshead, ...; Load, Force; case-insensitive; never a name with a
// word of a derived or summary quantity such as "Load rate" or "Maximum load"), units as
// `Name (unit)` or in a separate units row, then numeric rows. Delimiter (comma, semicolon,
// tab) is detected; with ; or tab a decimal comma is accepted, but not a column that mixes
// decimal points and commas; digit groups of three ("1,234.5", "1.234,5", "1 234,5") are read.
// Handles a UTF-8 BOM, UTF-16 (with or without its byte-order mark), CRLF, quoted fields and
// blank lines. Time must start at zero or later and never run backwards.
// A mostly negative load is negated, and so is a travel that falls from the first reading to the
// highest load (compression positive, each column on its own).
// Throws ConfigError "<file>[:<line>][: field '<column>']: <problem>" on anything it cannot read.
InstronData read_instron_csv(const std::filesystem::path& path);

// A lot's exports as a user names them: files as given, and a folder (Bluehill's
// "<sample>.is_comp_RawData") for the .csv files in it in natural order (Specimen_RawData_2
// before Specimen_RawData_10). Throws ConfigError "<folder>: holds no .csv file" for a folder
// without one.
std::vector<std::filesystem::path> lot_export_files(const std::vector<std::filesystem::path>& paths);

// "Load (kN)" -> {"Load", "kN"}; "Load" -> {"Load", ""}; "(kN)" -> {"", "kN"}.
std::pair<std::string, std::string> split_name_unit(std::string_view label);

// Measurement noise of an Instron 5581 with its load cell.
struct InstronNoise {
  double load_relative = 0.005;         // Gaussian sigma as a fraction of the reading (0.5 %)
  double position_absolute_m = 0.02e-3;  // uniform in +-this (stated +-0.02 mm accuracy)
  double sampling_hz = 500;             // the export's data rate
};

// Resamples `clean` onto a uniform time grid at sampling_hz (linear in time), then adds load
// and position noise. Deterministic for a seed on every standard library (hand-written
// transforms over std::mt19937). Throws std::invalid_argument for fewer than 2 points,
// decreasing time or a non-positive sampling rate.
Curve add_instron_noise(const Curve& clean, const InstronNoise& noise, std::uint32_t seed);

// Writes a Bluehill-style CSV that read_instron_csv reads back: quoted "key","value" header
// lines, "Time (s)","Extension (mm)","Load (N)", then rows with 9 significant digits.
// Throws ConfigError if the file cannot be written.
void write_instron_csv(const std::filesystem::path& path, const Curve& curve,
                       const HeaderLines& header);

}  // namespace graincal
