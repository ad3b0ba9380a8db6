#include "liggghts/output_parser.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <numbers>
#include <sstream>
#include <vector>

#include <fmt/format.h>

namespace graincal::liggghts {
namespace {

std::vector<std::string> split_ws(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  for (std::string word; in >> word;) out.push_back(word);
  return out;
}

bool to_double(const std::string& word, double& value) {
  // LIGGGHTS writes "nan"/"inf" as text; from_chars reads them and the caller rejects them.
  const auto* end = word.data() + word.size();
  auto [ptr, ec] = std::from_chars(word.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

Expected<Packing> parse_dump(const std::string& text, const std::string& source_name) {
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  std::size_t last_atoms_line = 0;
  std::vector<std::string> columns;
  std::vector<std::string> lines;
  while (std::getline(in, line)) {
    lines.push_back(line);
    ++line_no;
    if (line.rfind("ITEM: ATOMS", 0) == 0) {
      last_atoms_line = line_no;
      columns = split_ws(line.substr(11));
    }
  }
  if (last_atoms_line == 0) return fail(Failure::Kind::parse, source_name + ": no 'ITEM: ATOMS' section");
  auto column = [&](const std::string& name) -> int {
    for (std::size_t k = 0; k < columns.size(); ++k)
      if (columns[k] == name) return static_cast<int>(k);
    return -1;
  };
  const int cx = column("x"), cy = column("y"), cz = column("z"), cr = column("radius"), cm = column("mass"),
            cd = column("density"), cmol = column("mol");
  if (cx < 0 || cy < 0 || cz < 0 || cr < 0 || (cm < 0 && cd < 0))
    return fail(Failure::Kind::parse, source_name + ": dump lacks one of the columns x y z radius mass");
  Packing packing;
  for (std::size_t k = last_atoms_line; k < lines.size(); ++k) {
    const auto words = split_ws(lines[k]);
    if (words.empty()) continue;
    if (words.size() < columns.size())
      return fail(Failure::Kind::parse, fmt::format("{}:{}: expected {} columns, found {}", source_name, k + 1,
                                                    columns.size(), words.size()));
    double v[5];
    const int idx[5] = {cx, cy, cz, cr, cm >= 0 ? cm : cd};
    for (int c = 0; c < 5; ++c)
      if (!to_double(words[idx[c]], v[c]) || !std::isfinite(v[c]))
        return fail(Failure::Kind::nan, fmt::format("{}:{}: '{}' is not a finite number", source_name, k + 1, words[idx[c]]));
    Sphere s{v[0], v[1], v[2], v[3], 0};
    if (cmol >= 0) {
      double body = 0;
      if (!to_double(words[static_cast<std::size_t>(cmol)], body) || !(body >= 0 && body <= 1e15) || body != std::floor(body))
        return fail(Failure::Kind::parse, fmt::format("{}:{}: mol '{}' is not a body id", source_name, k + 1, words[static_cast<std::size_t>(cmol)]));
      s.body_id = static_cast<long>(body);
    }
    s.density_kg_m3 = cm >= 0 ? v[4] / (4.0 / 3.0 * std::numbers::pi * v[3] * v[3] * v[3]) : v[4];
    packing.spheres.push_back(s);
  }
  if (packing.spheres.empty()) return fail(Failure::Kind::parse, source_name + ": the dump holds no atoms");
  return packing;
}

Expected<std::vector<DumpFrame>> parse_dump_frames(const std::string& text, const std::string& source_name,
                                                  const std::vector<std::string>& columns) {
  std::vector<DumpFrame> frames;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  const auto next = [&](std::string& out) {
    ++line_no;
    return static_cast<bool>(std::getline(in, out));
  };
  // The first word of the line just read as a whole number >= 0.
  const auto whole = [&](long& value) {
    const auto words = split_ws(line);
    if (words.empty()) return false;
    const auto* end = words[0].data() + words[0].size();
    auto [ptr, ec] = std::from_chars(words[0].data(), end, value);
    return ec == std::errc() && ptr == end && value >= 0;
  };
  const auto bad = [&](const std::string& what) {
    return fail(Failure::Kind::parse, fmt::format("{}:{}: {}", source_name, line_no, what));
  };
  while (next(line)) {
    if (line.empty()) continue;
    if (line.rfind("ITEM: TIMESTEP", 0) != 0) return bad("expected 'ITEM: TIMESTEP'");
    DumpFrame frame;
    long atoms = 0;
    if (!next(line) || !whole(frame.step)) return bad("expected a time step");
    if (!frames.empty() && frame.step <= frames.back().step) return bad("the time steps do not increase");
    if (!next(line) || line.rfind("ITEM: NUMBER OF ATOMS", 0) != 0) return bad("expected 'ITEM: NUMBER OF ATOMS'");
    if (!next(line) || !whole(atoms)) return bad("expected a number of atoms");
    if (!next(line) || line.rfind("ITEM: BOX BOUNDS", 0) != 0) return bad("expected 'ITEM: BOX BOUNDS'");
    for (int k = 0; k < 3; ++k)
      if (!next(line)) return bad("the box bounds end early");
    if (!next(line) || line.rfind("ITEM: ATOMS", 0) != 0) return bad("expected 'ITEM: ATOMS'");
    const auto names = split_ws(line.substr(11));
    std::vector<std::size_t> index;
    for (const std::string& c : columns) {
      const auto it = std::find(names.begin(), names.end(), c);
      if (it == names.end()) return bad(fmt::format("the dump has no column '{}'", c));
      index.push_back(static_cast<std::size_t>(it - names.begin()));
    }
    frame.values.reserve(static_cast<std::size_t>(atoms) * columns.size());
    for (long a = 0; a < atoms; ++a) {
      if (!next(line)) return bad(fmt::format("the frame of step {} ends after {} of {} atoms", frame.step, a, atoms));
      const auto words = split_ws(line);
      if (words.size() != names.size()) return bad(fmt::format("expected {} columns, found {}", names.size(), words.size()));
      for (std::size_t k : index) {
        double v = 0;
        if (!to_double(words[k], v) || !std::isfinite(v))
          return fail(Failure::Kind::nan, fmt::format("{}:{}: '{}' is not a finite number", source_name, line_no, words[k]));
        frame.values.push_back(v);
      }
    }
    frame.atoms = static_cast<std::size_t>(atoms);
    frames.push_back(std::move(frame));
  }
  if (frames.empty()) return fail(Failure::Kind::parse, source_name + ": no dump frame");
  return frames;
}

namespace {

// The rows of `columns` finite numbers; `check` (if any) may refuse a row by its words with
// a message that follows "<file>:<line>: ".
using RowCheck = std::function<std::optional<std::string>(const std::vector<double>&, const std::vector<std::string>&)>;
Expected<std::vector<std::vector<double>>> checked_rows(const std::string& text, const std::string& source_name,
                                                        std::size_t columns, const RowCheck& check) {
  std::vector<std::vector<double>> rows;
  std::istringstream in(text);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const auto words = split_ws(line);
    if (words.size() != columns)
      return fail(Failure::Kind::parse,
                  fmt::format("{}:{}: expected {} columns, found {}", source_name, line_no, columns, words.size()));
    std::vector<double> v(columns);
    for (std::size_t c = 0; c < columns; ++c)
      if (!to_double(words[c], v[c]) || !std::isfinite(v[c]))
        return fail(Failure::Kind::nan, fmt::format("{}:{}: '{}' is not a finite number", source_name, line_no, words[c]));
    if (check)
      if (const auto problem = check(v, words))
        return fail(Failure::Kind::parse, fmt::format("{}:{}: {}", source_name, line_no, *problem));
    rows.push_back(std::move(v));
  }
  if (rows.empty()) return fail(Failure::Kind::parse, source_name + ": no data rows");
  return rows;
}

// The data rows of a deck's series file, the second column a stage id (a small whole number).
Expected<std::vector<std::vector<double>>> series_rows(const std::string& text, const std::string& source_name,
                                                       std::size_t columns) {
  // The deck's stage ids are small whole numbers; anything else is no series of a deck.
  return checked_rows(text, source_name, columns,
                      [](const std::vector<double>& v, const std::vector<std::string>& words) -> std::optional<std::string> {
                        if (v[1] >= 0 && v[1] <= 99 && v[1] == std::floor(v[1])) return std::nullopt;
                        return fmt::format("stage '{}' is not a stage number", words[1]);
                      });
}

}  // namespace

Expected<std::vector<std::vector<double>>> parse_numeric_rows(const std::string& text, const std::string& source_name,
                                                             std::size_t columns) {
  return checked_rows(text, source_name, columns, {});
}


Expected<TimeSeries> parse_series(const std::string& text, const std::string& source_name) {
  const auto rows = series_rows(text, source_name, 9);
  if (!rows) return tl::unexpected(rows.error());
  TimeSeries series;
  for (const auto& v : *rows) {
    series.time_s.push_back(v[0]);
    series.stage.push_back(static_cast<int>(v[1]));
    series.piston_z_m.push_back(v[2]);
    series.piston_force_n.push_back(v[3]);
    series.base_force_n.push_back(v[4]);
    series.wall_vertical_force_n.push_back(v[5]);
    series.wall_radial_force_n.push_back(v[6]);
    series.kinetic_energy_j.push_back(v[7]);
    series.bed_height_m.push_back(v[8]);
  }
  return series;
}

Expected<ChamberSeries> parse_chamber_series(const std::string& text, const std::string& source_name) {
  const auto rows = series_rows(text, source_name, 11);
  if (!rows) return tl::unexpected(rows.error());
  ChamberSeries series;
  for (const auto& v : *rows) {
    series.time_s.push_back(v[0]);
    series.stage.push_back(static_cast<int>(v[1]));
    series.lid_z_m.push_back(v[2]);
    series.lid_force_n.push_back(v[3]);
    series.base_force_n.push_back(v[4]);
    for (int w = 0; w < ChamberSeries::kWalls; ++w) series.wall_normal_force_n[w].push_back(v[5 + static_cast<std::size_t>(w)]);
    series.wall_vertical_force_n.push_back(v[9]);
    series.kinetic_energy_j.push_back(v[10]);
  }
  return series;
}

std::optional<Failure> classify_log(const std::string& log_text) {
  std::istringstream in(log_text);
  std::string line;
  while (std::getline(in, line)) {
    // Only printed lines start with the marker; the log also echoes the deck's commands.
    if (line.rfind("GRAINCAL_ERROR ", 0) == 0) return Failure{Failure::Kind::engine_error, line.substr(15)};
    if (line.find("Lost atoms") != std::string::npos || line.find("lost atoms") != std::string::npos)
      return Failure{Failure::Kind::lost_atoms, line};
    if (line.rfind("ERROR", 0) == 0) {
      if (line.find("Lost atoms") != std::string::npos) return Failure{Failure::Kind::lost_atoms, line};
      return Failure{Failure::Kind::engine_error, line};
    }
  }
  // NaN in any thermo row means the integration blew up.
  if (log_text.find(" nan ") != std::string::npos || log_text.find(" -nan ") != std::string::npos)
    return Failure{Failure::Kind::nan, "NaN in the LIGGGHTS output (the time step is too large or grains blew apart)"};
  return std::nullopt;
}

bool has_line_starting(const std::string& text, const std::string& marker) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(marker, 0) == 0) return true;
  return false;
}

std::optional<double> logged_number(const std::string& text, const std::string& key) {
  std::optional<double> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + " ", 0) != 0) continue;
    const auto words = split_ws(line.substr(key.size() + 1));
    double v = 0;
    if (words.size() == 1 && to_double(words.front(), v) && std::isfinite(v)) out = v;
  }
  return out;
}

std::string parse_version(const std::string& log_text) {
  const auto pos = log_text.find("LIGGGHTS (Version ");
  if (pos == std::string::npos) return "unknown";
  const auto start = pos + 18;
  const auto end = log_text.find(',', start);
  return log_text.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

std::optional<double> last_series_time(const std::string& series_text) {
  const auto end = series_text.find_last_not_of("\n ");
  if (end == std::string::npos) return std::nullopt;
  const auto start = series_text.rfind('\n', end);
  const auto words = split_ws(series_text.substr(start == std::string::npos ? 0 : start + 1, end + 1));
  double t = 0;
  if (words.empty() || !to_double(words[0], t)) return std::nullopt;
  return t;
}

}  // namespace graincal::liggghts
