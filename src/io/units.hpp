#pragma once
// Quantities as a lab writes them ("10 mm/min", "80 mm", "262.4 g", "11 MPa"), converted to SI
// at this edge. The table of units is fixed and documented in docs/job-reference.md ("Units");
// symbols are case-sensitive (mN is not MN).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <tl/expected.hpp>

namespace graincal {

struct UnitInfo {
  std::string_view symbol;   // as written: "mm/min"
  std::string_view si_unit;  // the SI unit it converts to: "m/s"
  double to_si;              // value in SI = value in this unit * to_si
};

// Every unit graincal reads, SI units included, grouped by SI unit.
const std::vector<UnitInfo>& unit_table();

// The unit symbols that convert to `si_unit`, comma-separated, for messages.
std::string units_of(std::string_view si_unit);

// The SI unit a field's name ends with: "loading_speed_m_s" -> "m/s", "fill_height_m" -> "m",
// "density_kg_m3" -> "kg/m3", "compliance_m_per_n" -> "m/N"; none for a dimensionless name.
std::optional<std::string> si_unit_of_field(std::string_view field_name);

// Factor to SI of `symbol` when it is a unit of `si_unit`; none otherwise.
std::optional<double> unit_to_si(std::string_view symbol, std::string_view si_unit);

// The same, the exact symbol first, else one that differs only in case: instrument exports
// write "KN" or "n" where a person writes "kN" and "N". A leading m or M keeps its case
// (milli against mega): "MN" is no millinewton, and "MM" is refused rather than guessed.
std::optional<double> unit_to_si_any_case(std::string_view symbol, std::string_view si_unit);
// The table's symbol that `symbol` matches but for the case of its leading m or M prefix
// ("MN": "mN"), which unit_to_si_any_case refuses; none otherwise.
std::optional<std::string> unit_differing_in_prefix_case(std::string_view symbol, std::string_view si_unit);

// "10 mm/min" in m/s -> 1.6667e-4. The number is a TOML-style decimal (point, optional
// exponent); the unit follows with or without a space. The error says what is wrong with the
// text (no number, no unit, an unknown unit, or a unit of another quantity), without a location.
tl::expected<double, std::string> parse_quantity(std::string_view text, std::string_view si_unit);

}  // namespace graincal
