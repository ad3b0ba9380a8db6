#include "io/instron.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdint>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string_view>

#include <fmt/format.h>

#include "core/error.hpp"
#include "io/units.hpp"

namespace graincal {
namespace {

namespace fs = std::filesystem;

// ---- Errors: one format for every message, "<file>[:<line>][: field '<column>']: <problem>".

struct Where {
  const fs::path& path;
  std::size_t line = 0;  // 1-based; 0: the whole file
  std::string_view field = {};
};

[[noreturn]] void fail_at(const Where& where, std::string_view problem) {
  std::string message = where.path.string();
  if (where.line > 0) message += fmt::format(":{}", where.line);
  if (!where.field.empty()) message += fmt::format(": field '{}'", where.field);
  throw ConfigError(fmt::format("{}: {}", message, problem));
}

std::string lower(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

// ---- Lines: the file without BOM and CR, blank lines dropped, 1-based numbers kept.

struct Line {
  std::size_t number;
  std::string text;
};

// A Windows export may be UTF-16 (a byte-order mark, or a NUL beside every ASCII byte); it is
// decoded to UTF-8, surrogate pairs included. Anything else is taken as UTF-8 as it is.
std::string utf8_of(const std::string& bytes) {
  bool little = bytes.starts_with("\xFF\xFE"), big = bytes.starts_with("\xFE\xFF");
  std::size_t start = little || big ? 2 : 0;
  if (!little && !big && bytes.size() >= 4) {
    const auto nul_share = [&](std::size_t parity) {
      std::size_t nul = 0, total = 0;
      for (std::size_t i = parity; i < std::min<std::size_t>(bytes.size(), 4096); i += 2, ++total) nul += bytes[i] == '\0';
      return total ? static_cast<double>(nul) / static_cast<double>(total) : 0.0;
    };
    little = nul_share(1) > 0.9;  // "T\0i\0m\0e\0"
    big = !little && nul_share(0) > 0.9;
  }
  if (!little && !big) return bytes;
  std::string out;
  const auto unit = [&](std::size_t i) {
    const auto lo = static_cast<unsigned char>(bytes[i + (little ? 0 : 1)]);
    const auto hi = static_cast<unsigned char>(bytes[i + (little ? 1 : 0)]);
    return static_cast<std::uint32_t>(hi << 8 | lo);
  };
  for (std::size_t i = start; i + 1 < bytes.size(); i += 2) {
    std::uint32_t c = unit(i);
    if (c >= 0xD800 && c < 0xDC00 && i + 3 < bytes.size()) {  // a surrogate pair
      c = 0x10000 + ((c - 0xD800) << 10) + (unit(i + 2) - 0xDC00);
      i += 2;
    }
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | c >> 6);
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | c >> 12);
      out += static_cast<char>(0x80 | (c >> 6 & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | c >> 18);
      out += static_cast<char>(0x80 | (c >> 12 & 0x3F));
      out += static_cast<char>(0x80 | (c >> 6 & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }
  return out;
}

std::vector<Line> read_lines(const fs::path& path) {
  if (!fs::exists(path)) fail_at({path}, "file not found");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_at({path}, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string content = utf8_of(buffer.str());
  if (content.starts_with("\xEF\xBB\xBF")) content.erase(0, 3);

  std::vector<Line> lines;
  std::istringstream stream(content);
  std::string text;
  for (std::size_t number = 1; std::getline(stream, text); ++number) {
    if (!text.empty() && text.back() == '\r') text.pop_back();
    if (!trim(text).empty()) lines.push_back({number, text});
  }
  if (lines.empty()) fail_at({path}, "file is empty");
  return lines;
}

// ---- Fields.

// Delimiters outside quotes decide: any tab makes a tab file, else any ';' a semicolon file
// (these two allow decimal commas, so commas cannot decide), else comma.
char detect_delimiter(const std::vector<Line>& lines) {
  bool has_semicolon = false;
  for (const Line& line : lines) {
    bool quoted = false;
    for (char c : line.text) {
      if (c == '"') quoted = !quoted;
      if (quoted) continue;
      if (c == '\t') return '\t';
      has_semicolon = has_semicolon || c == ';';
    }
  }
  return has_semicolon ? ';' : ',';
}

// Splits one line; a quoted field may hold delimiters and "" for a quote. Fields are trimmed.
std::vector<std::string> split_fields(std::string_view text, char delimiter) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"' && quoted && i + 1 < text.size() && text[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == delimiter && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  for (std::string& field : fields) field = std::string(trim(field));
  return fields;
}

// Digit-group separators of the locales Bluehill and Excel export in: a (no-break, thin) space
// or an apostrophe, and a comma or point when the other one ends the number ("1,234.5",
// "1.234,5"). Only groups of exactly three digits count, so "12,5" stays a decimal comma.
bool is_grouped(std::string_view integer_part, std::string_view separator) {
  std::size_t digits = 0, groups = 0, pos = 0;
  if (integer_part.starts_with('-') || integer_part.starts_with('+')) pos = 1;
  while (pos < integer_part.size() && std::isdigit(static_cast<unsigned char>(integer_part[pos]))) ++pos, ++digits;
  if (digits < 1 || digits > 3) return false;
  while (pos < integer_part.size()) {
    if (integer_part.substr(pos, separator.size()) != separator) return false;
    pos += separator.size();
    std::size_t group = 0;
    while (pos < integer_part.size() && std::isdigit(static_cast<unsigned char>(integer_part[pos]))) ++pos, ++group;
    if (group != 3) return false;
    ++groups;
  }
  return groups > 0;
}

// A field's number as from_chars reads it ('.' decimal, no groups), and the decimal mark the
// field wrote ('\0' when none), which the mixed-decimals check compares down a column.
struct NumberText {
  std::string text;
  char decimal_mark = '\0';
};

NumberText normalised_number(std::string text, char delimiter) {
  for (std::string_view space : {"\xC2\xA0", "\xE2\x80\xAF", "\xE2\x80\x89", " ", "'"}) {
    const auto first = text.find(space);
    if (first == std::string::npos) continue;
    const auto end = text.find_first_of(".,eE", first);
    if (!is_grouped(std::string_view(text).substr(0, end), space)) continue;
    std::string out;
    for (std::size_t i = 0; i < text.size();) {
      if (i < end && text.compare(i, space.size(), space) == 0) {
        i += space.size();
      } else {
        out += text[i++];
      }
    }
    text = out;
  }
  const auto point = text.rfind('.'), comma = text.rfind(',');
  if (point != std::string::npos && comma != std::string::npos) {
    const bool comma_decimal = comma > point;
    const std::size_t decimal = comma_decimal ? comma : point;
    const std::string_view group = comma_decimal ? "." : ",";
    if (is_grouped(std::string_view(text).substr(0, decimal), group)) {
      std::string out;
      for (std::size_t i = 0; i < text.size(); ++i)
        if (i >= decimal || text[i] != group[0]) out += text[i];
      if (comma_decimal) out[out.find(',')] = '.';
      return {out, comma_decimal ? ',' : '.'};
    }
    return {text, '.'};  // "1.2,3": neither reading; from_chars refuses it below
  }
  if (comma != std::string::npos && delimiter == ',') {
    // A quoted "1,234" in a comma file groups digits; a decimal comma needs ';' or tab.
    if (is_grouped(text, ",")) text.erase(std::remove(text.begin(), text.end(), ','), text.end());
    return {text, '\0'};
  }
  if (comma != std::string::npos) {
    text[comma] = '.';
    return {text, ','};
  }
  return {text, point != std::string::npos ? '.' : '\0'};
}

// The number of a normalised_number() text.
std::optional<double> number_of(std::string_view view) {
  if (view.starts_with('+')) view.remove_prefix(1);  // from_chars rejects a leading '+'
  double value = 0;
  const auto [end, error] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (error != std::errc() || end != view.data() + view.size() || view.empty()) return {};
  return value;
}

std::optional<double> to_number(const std::string& field, char delimiter) {
  return number_of(normalised_number(field, delimiter).text);
}

// `field` as written (for the message) and its normalised_number().
double parse_number(const std::string& field, const NumberText& number, const Where& where) {
  const std::optional<double> value = number_of(number.text);
  if (!value) fail_at(where, fmt::format("cannot read '{}' as a number", field));
  if (!std::isfinite(*value)) fail_at(where, fmt::format("value '{}' is not finite", field));
  return *value;
}

// ---- Columns.

enum class Quantity { time, displacement, load };
constexpr std::array quantity_names{"Time", "Extension", "Load"};

// A column names its quantity by a word of its name, as the testing programs spell it (Bluehill
// "Compressive extension", "Crosshead", testXpert "Standard travel" and "Standard force", "Test
// time"); a name with a word of a derived or summary quantity ("Load rate", "Load at break",
// "Maximum load", "Compressive strain") or with words of two quantities names none.
std::optional<Quantity> quantity_of(std::string_view name) {
  static const std::array<std::vector<std::string_view>, 3> words_of{{
      {"time"},
      {"extension", "position", "displacement", "travel", "crosshead", "deformation", "deflection", "stroke"},
      {"load", "force"},
  }};
  static const std::vector<std::string_view> refusing{"rate",   "speed", "velocity", "strain",  "stress", "energy",
                                                      "at",     "max",   "maximum",  "min",     "minimum", "peak",
                                                      "break",  "limit", "mean",     "average", "modulus", "per"};
  std::vector<std::string> words(1);
  for (char c : lower(name)) {
    if (std::isalnum(static_cast<unsigned char>(c))) {
      words.back() += c;
    } else if (!words.back().empty()) {
      words.emplace_back();
    }
  }
  std::optional<Quantity> found;
  for (const std::string& word : words) {
    if (std::find(refusing.begin(), refusing.end(), word) != refusing.end()) return {};
    for (std::size_t q = 0; q < words_of.size(); ++q) {
      if (std::find(words_of[q].begin(), words_of[q].end(), word) == words_of[q].end()) continue;
      if (found && *found != static_cast<Quantity>(q)) return {};
      found = static_cast<Quantity>(q);
    }
  }
  return found;
}

std::string_view si_unit_of(Quantity quantity) {
  static constexpr std::array<std::string_view, 3> si_units{"s", "m", "N"};
  return si_units[static_cast<std::size_t>(quantity)];
}

struct Column {
  std::size_t index = 0;
  std::string label;  // as written in the file, for messages
  std::string unit;
  double to_si = 1;
};

using Columns = std::array<std::optional<Column>, 3>;  // indexed by Quantity

// The first occurrence of each quantity among the labels.
Columns find_columns(const std::vector<std::string>& labels) {
  Columns columns;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    const auto [name, unit] = split_name_unit(labels[i]);
    const std::optional<Quantity> quantity = quantity_of(name);
    if (!quantity) continue;
    auto& column = columns[static_cast<std::size_t>(*quantity)];
    if (!column) column = Column{i, labels[i], unit};
  }
  return columns;
}

std::size_t count_found(const Columns& columns) {
  return static_cast<std::size_t>(std::count_if(columns.begin(), columns.end(),
                                                [](const auto& c) { return c.has_value(); }));
}

// A units row follows the names when none of its fields is a number: "(s),(mm),(N)".
bool is_units_row(const std::vector<std::string>& fields, char delimiter) {
  return std::none_of(fields.begin(), fields.end(),
                      [&](const std::string& f) { return to_number(f, delimiter).has_value(); });
}

// Units come from "Name (unit)", else from the units row; then each converts to SI.
void resolve_units(Columns& columns, const std::vector<std::string>* units_row,
                   std::size_t units_line, const Where& names_at) {
  for (std::size_t q = 0; q < columns.size(); ++q) {
    Column& column = *columns[q];
    Where where{names_at.path, names_at.line, column.label};
    if (column.unit.empty() && units_row && column.index < units_row->size()) {
      const std::string& cell = (*units_row)[column.index];
      column.unit = cell.starts_with('(') ? split_name_unit(cell).second : cell;
      where.line = units_line;
    }
    if (column.unit.empty()) fail_at(where, "no unit given");
    const std::string_view si_unit = si_unit_of(static_cast<Quantity>(q));
    const std::optional<double> to_si = unit_to_si_any_case(column.unit, si_unit);
    if (!to_si) {
      if (const auto near = unit_differing_in_prefix_case(column.unit, si_unit))
        fail_at(where, fmt::format("unit '{}' is '{}' only with its prefix's case changed (m is milli, M mega): write the "
                                   "unit the column holds",
                                   column.unit, *near));
      fail_at(where, fmt::format("unknown unit '{}'", column.unit));
    }
    column.to_si = *to_si;
  }
}

// ---- The file's parts.

HeaderLines parse_header(const std::vector<Line>& lines, std::size_t end, char delimiter) {
  HeaderLines header;
  for (std::size_t i = 0; i < end; ++i) {
    std::vector<std::string> fields = split_fields(lines[i].text, delimiter);
    std::string value;
    for (std::size_t f = 1; f < fields.size(); ++f)
      value += (f > 1 ? std::string(1, delimiter) : "") + fields[f];
    header.emplace_back(fields[0], value);
  }
  return header;
}

// A `Synthetic` key says so by its value; any other header line says so by the word itself.
bool says_synthetic(const HeaderLines& header) {
  for (const auto& [key, value] : header) {
    if (lower(key) == "synthetic") {
      const std::string answer = lower(value);
      return answer != "false" && answer != "no" && answer != "0";
    }
    if (lower(key).find("synthetic") != std::string::npos ||
        lower(value).find("synthetic") != std::string::npos)
      return true;
  }
  return false;
}

// The column-name line is the first naming at least two of Time, Extension and Load: a single
// match could be a header key such as "Time".
std::size_t find_names_line(const std::vector<Line>& lines, char delimiter, const fs::path& path) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (count_found(find_columns(split_fields(lines[i].text, delimiter))) >= 2) return i;
  fail_at({path}, "no column-name line with Time, Extension and Load columns");
}

Curve parse_rows(const std::vector<Line>& lines, std::size_t first, const Columns& columns,
                 const std::vector<std::string>& labels, char delimiter, const fs::path& path) {
  Curve curve;
  std::array<std::vector<double>*, 3> targets{&curve.time_s, &curve.displacement_m,
                                              &curve.force_n};
  // Per column, the first line that wrote a decimal point and the first that wrote a comma:
  // an export mixing both in one column (pasted from two machines) is refused, not guessed.
  std::array<std::size_t, 3> point_line{}, comma_line{};
  for (std::size_t i = first; i < lines.size(); ++i) {
    const std::vector<std::string> fields = split_fields(lines[i].text, delimiter);
    if (fields.size() < labels.size())
      fail_at({path, lines[i].number, labels[fields.size()]},
              fmt::format("missing (row has {} of {} fields)", fields.size(), labels.size()));
    for (std::size_t q = 0; q < columns.size(); ++q) {
      const Column& column = *columns[q];
      const Where where{path, lines[i].number, column.label};
      const std::string& text = fields[column.index];
      const NumberText number = normalised_number(text, delimiter);
      if (number.decimal_mark == '.' && point_line[q] == 0) point_line[q] = lines[i].number;
      if (number.decimal_mark == ',' && comma_line[q] == 0) comma_line[q] = lines[i].number;
      if (point_line[q] != 0 && comma_line[q] != 0)
        fail_at(where, fmt::format("mixes a decimal point (line {}) and a decimal comma (line {}) in one column",
                                   point_line[q], comma_line[q]));
      targets[q]->push_back(parse_number(text, number, where) * column.to_si);
    }
    // Time starts at zero or later and never runs backwards.
    const std::vector<double>& t = curve.time_s;
    const Where at_time{path, lines[i].number, columns[0]->label};
    if (t.size() == 1 && t.front() < 0) fail_at(at_time, fmt::format("time starts below zero ({} s)", t.front()));
    if (t.size() > 1 && t.back() < t[t.size() - 2])
      fail_at(at_time, fmt::format("time goes backwards ({} s after {} s on line {})", t.back(), t[t.size() - 2],
                                   lines[i - 1].number));
  }
  if (curve.size() < 2)
    fail_at({path}, fmt::format("needs at least 2 data rows, found {}", curve.size()));
  return curve;
}

// Bluehill can record compression as negative extension and load, and some methods sign the
// two differently (a negative load beside a positive "Compressive extension"). Positive is
// compression inside graincal: a mostly negative load (more negative than positive readings)
// flips the load, and an extension that falls from the first reading to the highest load flips
// the extension.
void make_compression_positive(Curve& curve) {
  const auto negative = std::count_if(curve.force_n.begin(), curve.force_n.end(),
                                      [](double f) { return f < 0; });
  const auto positive = std::count_if(curve.force_n.begin(), curve.force_n.end(),
                                      [](double f) { return f > 0; });
  if (negative > positive)
    for (double& f : curve.force_n) f = -f;
  const auto peak = std::max_element(curve.force_n.begin(), curve.force_n.end()) - curve.force_n.begin();
  if (curve.displacement_m[static_cast<std::size_t>(peak)] < curve.displacement_m.front())
    for (double& d : curve.displacement_m) d = -d;
}

// ---- Noise.

// Linear interpolation in time onto t0, t0 + 1/hz, ... up to the last time.
Curve resample_uniform(const Curve& clean, double sampling_hz) {
  const std::vector<double>& t = clean.time_s;
  const double span_s = t.back() - t.front();
  // The small epsilon keeps the last grid point when the span is a whole number of steps.
  const auto count = static_cast<std::size_t>(std::floor(span_s * sampling_hz + 1e-9)) + 1;
  Curve out;
  std::size_t j = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double time = t.front() + static_cast<double>(i) / sampling_hz;
    while (j + 2 < t.size() && t[j + 1] <= time) ++j;
    const double step = t[j + 1] - t[j];
    const double w = step > 0 ? std::clamp((time - t[j]) / step, 0.0, 1.0) : 1.0;
    out.time_s.push_back(time);
    out.displacement_m.push_back(clean.displacement_m[j] +
                                 w * (clean.displacement_m[j + 1] - clean.displacement_m[j]));
    out.force_n.push_back(clean.force_n[j] + w * (clean.force_n[j + 1] - clean.force_n[j]));
  }
  return out;
}

// std::normal_distribution and std::uniform_real_distribution differ between standard
// libraries, so the transforms are written here: only std::mt19937 is specified bit for bit.
class NoiseSource {
 public:
  explicit NoiseSource(std::uint32_t seed) : engine_(seed) {}

  // In (0, 1), never 0, so that log() below is finite.
  double uniform() { return (static_cast<double>(engine_()) + 0.5) / 4294967296.0; }

  // Box-Muller: two uniforms give two independent standard normals; the second is kept.
  double normal() {
    if (spare_) return *std::exchange(spare_, std::nullopt);
    const double radius = std::sqrt(-2.0 * std::log(uniform()));
    const double angle = 2.0 * std::numbers::pi * uniform();
    spare_ = radius * std::sin(angle);
    return radius * std::cos(angle);
  }

 private:
  std::mt19937 engine_;
  std::optional<double> spare_;
};

std::string csv_quoted(std::string_view text) {
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace

std::pair<std::string, std::string> split_name_unit(std::string_view label) {
  const auto open = label.rfind('(');
  if (open == std::string_view::npos || !label.ends_with(')')) return {std::string(trim(label)), ""};
  return {std::string(trim(label.substr(0, open))),
          std::string(trim(label.substr(open + 1, label.size() - open - 2)))};
}

namespace {

// Natural order: runs of digits compare as numbers, the rest without regard to case.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  const auto digit = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; };
  while (i < a.size() && j < b.size()) {
    if (digit(a[i]) && digit(b[j])) {
      std::size_t i_end = i, j_end = j;
      while (i_end < a.size() && digit(a[i_end])) ++i_end;
      while (j_end < b.size() && digit(b[j_end])) ++j_end;
      std::string_view x(a.data() + i, i_end - i), y(b.data() + j, j_end - j);
      while (x.size() > 1 && x.front() == '0') x.remove_prefix(1);
      while (y.size() > 1 && y.front() == '0') y.remove_prefix(1);
      if (x.size() != y.size()) return x.size() < y.size();
      if (x != y) return x < y;
      i = i_end;
      j = j_end;
    } else {
      const int ca = std::tolower(static_cast<unsigned char>(a[i])), cb = std::tolower(static_cast<unsigned char>(b[j]));
      if (ca != cb) return ca < cb;
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j || (a.size() - i == b.size() - j && a < b);
}

}  // namespace

std::vector<std::filesystem::path> lot_export_files(const std::vector<std::filesystem::path>& paths) {
  std::vector<fs::path> out;
  for (const fs::path& path : paths) {
    if (!fs::is_directory(path)) {
      out.push_back(path);
      continue;
    }
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(path))
      if (entry.is_regular_file() && lower(entry.path().extension().string()) == ".csv") found.push_back(entry.path());
    if (found.empty()) throw ConfigError(fmt::format("{}: holds no .csv file", path.string()));
    std::sort(found.begin(), found.end(),
              [](const fs::path& a, const fs::path& b) { return natural_less(a.filename().string(), b.filename().string()); });
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

InstronData read_instron_csv(const std::filesystem::path& path) {
  const std::vector<Line> lines = read_lines(path);
  const char delimiter = detect_delimiter(lines);
  const std::size_t names = find_names_line(lines, delimiter, path);
  const std::vector<std::string> labels = split_fields(lines[names].text, delimiter);
  Columns columns = find_columns(labels);
  for (std::size_t q = 0; q < columns.size(); ++q)
    if (!columns[q])
      fail_at({path, lines[names].number}, fmt::format("no {} column", quantity_names[q]));

  std::size_t first_row = names + 1;
  std::optional<std::vector<std::string>> units_row;
  if (first_row < lines.size()) {
    std::vector<std::string> fields = split_fields(lines[first_row].text, delimiter);
    if (is_units_row(fields, delimiter)) units_row = std::move(fields);
  }
  resolve_units(columns, units_row ? &*units_row : nullptr,
                units_row ? lines[first_row].number : 0, {path, lines[names].number});
  if (units_row) ++first_row;

  InstronData data{path, parse_header(lines, names, delimiter), {}, delimiter != ',', {}, false};
  for (std::size_t i = 0; i < names; ++i) data.header_line_numbers.push_back(lines[i].number);
  data.curve = parse_rows(lines, first_row, columns, labels, delimiter, path);
  make_compression_positive(data.curve);
  data.synthetic = says_synthetic(data.header);
  return data;
}

Curve add_instron_noise(const Curve& clean, const InstronNoise& noise, std::uint32_t seed) {
  if (clean.size() < 2 || clean.time_s.size() != clean.size() ||
      clean.force_n.size() != clean.size())
    throw std::invalid_argument("add_instron_noise: needs at least 2 points of equal length");
  if (!std::is_sorted(clean.time_s.begin(), clean.time_s.end()))
    throw std::invalid_argument("add_instron_noise: time must not decrease");
  if (!(noise.sampling_hz > 0))
    throw std::invalid_argument("add_instron_noise: sampling_hz must be positive");

  Curve noisy = resample_uniform(clean, noise.sampling_hz);
  NoiseSource source(seed);
  // Per sample: load first, then position, so a seed gives the same file everywhere.
  for (std::size_t i = 0; i < noisy.size(); ++i) {
    noisy.force_n[i] += noise.load_relative * std::abs(noisy.force_n[i]) * source.normal();
    noisy.displacement_m[i] += noise.position_absolute_m * (2.0 * source.uniform() - 1.0);
  }
  return noisy;
}

void write_instron_csv(const std::filesystem::path& path, const Curve& curve,
                       const HeaderLines& header) {
  if (curve.time_s.size() != curve.size() || curve.force_n.size() != curve.size())
    throw std::invalid_argument("write_instron_csv: curve columns differ in length");
  std::ofstream out(path, std::ios::binary);
  if (!out) fail_at({path}, "cannot write file");
  for (const auto& [key, value] : header)
    out << csv_quoted(key) << ',' << csv_quoted(value) << '\n';
  out << "\"Time (s)\",\"Extension (mm)\",\"Load (N)\"\n";
  for (std::size_t i = 0; i < curve.size(); ++i)
    out << fmt::format("{:.9g},{:.9g},{:.9g}\n", curve.time_s[i], curve.displacement_m[i] * 1e3,
                       curve.force_n[i]);
  if (!out.flush()) fail_at({path}, "cannot write file");
}

}  // namespace graincal
