#include "io/units.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>

#include <fmt/format.h>

namespace graincal {

const std::vector<UnitInfo>& unit_table() {
  // Exact factors where the definition is exact (inch 0.0254 m, lbf 4.4482216152605 N, psi
  // = lbf/in^2, kgf 9.80665 N by the standard gravity); min = 60 s. Bluehill writes seconds as
  // "sec".
  static const std::vector<UnitInfo> table = {
      {"m", "m", 1.0},          {"cm", "m", 1e-2},         {"mm", "m", 1e-3},
      {"um", "m", 1e-6},        {"µm", "m", 1e-6},         {"in", "m", 0.0254},
      {"s", "s", 1.0},          {"sec", "s", 1.0},         {"ms", "s", 1e-3},         {"min", "s", 60.0},
      {"h", "s", 3600.0},
      {"m/s", "m/s", 1.0},      {"mm/s", "m/s", 1e-3},     {"mm/min", "m/s", 1e-3 / 60},
      {"m/min", "m/s", 1.0 / 60}, {"in/min", "m/s", 0.0254 / 60},
      {"N", "N", 1.0},          {"mN", "N", 1e-3},         {"kN", "N", 1e3},
      {"daN", "N", 10.0},       {"lbf", "N", 4.4482216152605}, {"kgf", "N", 9.80665},
      {"Pa", "Pa", 1.0},        {"kPa", "Pa", 1e3},        {"MPa", "Pa", 1e6},
      {"GPa", "Pa", 1e9},       {"psi", "Pa", 4.4482216152605 / (0.0254 * 0.0254)},
      {"kg", "kg", 1.0},        {"g", "kg", 1e-3},         {"mg", "kg", 1e-6},
      {"kg/m3", "kg/m3", 1.0},  {"kg/m^3", "kg/m3", 1.0},  {"g/cm3", "kg/m3", 1e3},
      {"g/cm^3", "kg/m3", 1e3},
      {"J", "J", 1.0},          {"mJ", "J", 1e-3},         {"uJ", "J", 1e-6},
      {"nJ", "J", 1e-9},
      {"J/m3", "J/m3", 1.0},    {"J/m^3", "J/m3", 1.0},    {"kJ/m3", "J/m3", 1e3},
      {"kJ/m^3", "J/m3", 1e3},
      {"N/m", "N/m", 1.0},      {"N/mm", "N/m", 1e3},      {"kN/mm", "N/m", 1e6},
      {"m/N", "m/N", 1.0},      {"mm/N", "m/N", 1e-3},     {"mm/kN", "m/N", 1e-6},
      {"um/N", "m/N", 1e-6},
      {"Hz", "Hz", 1.0},        {"kHz", "Hz", 1e3},
  };
  return table;
}

std::string units_of(std::string_view si_unit) {
  std::string out;
  for (const UnitInfo& unit : unit_table())
    if (unit.si_unit == si_unit) out += (out.empty() ? "" : ", ") + std::string(unit.symbol);
  return out;
}

std::optional<std::string> si_unit_of_field(std::string_view field_name) {
  // Longest suffixes first: "_m_s" before "_s", "_kg_m3" before "_m3".
  static const std::array<std::pair<std::string_view, std::string_view>, 13> suffixes{{
      {"_j_per_particle", "J"}, {"_m_per_n", "m/N"}, {"_kg_m3", "kg/m3"}, {"_j_m3", "J/m3"},
      {"_m_s", "m/s"},          {"_n_m", "N/m"},     {"_pa", "Pa"},       {"_kg", "kg"},
      {"_hz", "Hz"},            {"_m", "m"},         {"_s", "s"},         {"_n", "N"},
      {"_j", "J"},
  }};
  for (const auto& [suffix, unit] : suffixes)
    if (field_name.ends_with(suffix)) return std::string(unit);
  return std::nullopt;
}

std::optional<double> unit_to_si(std::string_view symbol, std::string_view si_unit) {
  // The Greek mu (U+03BC) some keyboards give spells the micro sign (U+00B5) of the table.
  std::string spelled(symbol);
  if (spelled.starts_with("\xCE\xBC")) spelled.replace(0, 2, "\xC2\xB5");
  for (const UnitInfo& unit : unit_table())
    if (unit.symbol == spelled && unit.si_unit == si_unit) return unit.to_si;
  return std::nullopt;
}

namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

// The table's symbols that differ from `symbol` in case only: whether the first differs in
// the case of an m or M that is a prefix (milli against mega: the rest is a unit of its own).
bool prefix_case_differs(std::string_view symbol, const UnitInfo& unit) {
  if (symbol.size() < 2 || (symbol[0] != 'm' && symbol[0] != 'M') || symbol[0] == unit.symbol[0]) return false;
  return unit_to_si(unit.symbol.substr(1), unit.si_unit).has_value();
}

}  // namespace

std::optional<double> unit_to_si_any_case(std::string_view symbol, std::string_view si_unit) {
  if (const auto exact = unit_to_si(symbol, si_unit)) return exact;
  for (const UnitInfo& unit : unit_table())
    if (unit.si_unit == si_unit && lower(unit.symbol) == lower(symbol) && !prefix_case_differs(symbol, unit)) return unit.to_si;
  return std::nullopt;
}

std::optional<std::string> unit_differing_in_prefix_case(std::string_view symbol, std::string_view si_unit) {
  for (const UnitInfo& unit : unit_table())
    if (unit.si_unit == si_unit && lower(unit.symbol) == lower(symbol) && prefix_case_differs(symbol, unit))
      return std::string(unit.symbol);
  return std::nullopt;
}

tl::expected<double, std::string> parse_quantity(std::string_view text, std::string_view si_unit) {
  const auto trim = [](std::string_view s) {
    const auto first = s.find_first_not_of(" \t");
    return first == std::string_view::npos ? std::string_view{} : s.substr(first, s.find_last_not_of(" \t") - first + 1);
  };
  const std::string_view body = trim(text);
  std::string_view number = body;
  if (number.starts_with('+')) number.remove_prefix(1);  // from_chars rejects a leading '+'
  double value = 0;
  const auto [end, error] = std::from_chars(number.data(), number.data() + number.size(), value);
  if (error != std::errc() || end == number.data())
    return tl::unexpected(fmt::format("\"{}\" is not a number with a unit (units of {}: {})", text, si_unit, units_of(si_unit)));
  if (!std::isfinite(value)) return tl::unexpected(fmt::format("\"{}\" is not finite", text));
  const std::string_view symbol = trim(std::string_view(end, static_cast<std::size_t>(number.data() + number.size() - end)));
  if (symbol.empty())
    return tl::unexpected(fmt::format("\"{}\" has no unit (give one of {}, or write a plain number in {})", text,
                                      units_of(si_unit), si_unit));
  if (const auto factor = unit_to_si(symbol, si_unit)) return value * *factor;
  const auto known = std::find_if(unit_table().begin(), unit_table().end(),
                                  [&](const UnitInfo& u) { return u.symbol == symbol; });
  if (known != unit_table().end())
    return tl::unexpected(fmt::format("'{}' in \"{}\" is a unit of {}, not of {} (give one of {})", symbol, text,
                                      known->si_unit, si_unit, units_of(si_unit)));
  return tl::unexpected(fmt::format("unknown unit '{}' in \"{}\" (units of {}: {})", symbol, text, si_unit,
                                    units_of(si_unit)));
}

}  // namespace graincal
