// Quantities with units in job and material files: every unit of the table converts as its
// definition says, a job written with units reads as the same job in SI numbers, and a wrong
// or unknown unit is an error naming file, line and field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/text_file.hpp"
#include "io/config.hpp"
#include "io/units.hpp"

using namespace graincal;

namespace {

const std::string kDir = std::string(GRAINCAL_TEST_DATA) + "/config/";

struct UnitCase {
  const char* text;
  const char* si_unit;
  double expected_si;  // written from the unit's definition, not from the table
};

// One case per unit of unit_table(); UnitTable.EveryUnitHasACase makes a new unit add one.
const UnitCase kCases[] = {
    {"2 m", "m", 2},
    {"2 cm", "m", 0.02},
    {"80 mm", "m", 0.08},
    {"350 um", "m", 3.5e-4},
    {"350 µm", "m", 3.5e-4},
    {"350 \xCE\xBCm", "m", 3.5e-4},  // the Greek mu spells the micro sign
    {"1 in", "m", 0.0254},
    {"3 s", "s", 3},
    {"3 sec", "s", 3},
    {"250 ms", "s", 0.25},
    {"1.5 min", "s", 90},
    {"2 h", "s", 7200},
    {"0.02 m/s", "m/s", 0.02},
    {"20 mm/s", "m/s", 0.02},
    {"10 mm/min", "m/s", 10e-3 / 60},
    {"0.6 m/min", "m/s", 0.01},
    {"1 in/min", "m/s", 0.0254 / 60},
    {"800 N", "N", 800},
    {"500 mN", "N", 0.5},
    {"0.8 kN", "N", 800},
    {"1 lbf", "N", 0.45359237 * 9.80665},
    {"8 daN", "N", 80},
    {"1 kgf", "N", 9.80665},
    {"100 Pa", "Pa", 100},
    {"100 kPa", "Pa", 1e5},
    {"11 MPa", "Pa", 11e6},
    {"78.8 GPa", "Pa", 78.8e9},
    {"1 psi", "Pa", 0.45359237 * 9.80665 / (0.0254 * 0.0254)},
    {"0.2624 kg", "kg", 0.2624},
    {"262.4 g", "kg", 0.2624},
    {"500 mg", "kg", 5e-4},
    {"759 kg/m3", "kg/m3", 759},
    {"759 kg/m^3", "kg/m3", 759},
    {"0.759 g/cm3", "kg/m3", 759},
    {"7.85 g/cm^3", "kg/m3", 7850},
    {"2 J", "J", 2},
    {"2 mJ", "J", 2e-3},
    {"2 uJ", "J", 2e-6},
    {"10 nJ", "J", 1e-8},
    {"2e6 J/m3", "J/m3", 2e6},
    {"2e6 J/m^3", "J/m3", 2e6},
    {"2000 kJ/m3", "J/m3", 2e6},
    {"2000 kJ/m^3", "J/m3", 2e6},
    {"5e6 N/m", "N/m", 5e6},
    {"5000 N/mm", "N/m", 5e6},
    {"5 kN/mm", "N/m", 5e6},
    {"2e-7 m/N", "m/N", 2e-7},
    {"2e-4 mm/N", "m/N", 2e-7},
    {"0.2 mm/kN", "m/N", 2e-7},
    {"0.2 um/N", "m/N", 2e-7},
    {"500 Hz", "Hz", 500},
    {"0.5 kHz", "Hz", 500},
};

// Relative tolerance of a few ulps: each case is one multiplication (or a division by 60).
constexpr double kRelative = 1e-14;

std::string job_error(const std::string& name) {
  try {
    load_job_file(kDir + name);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(UnitTable, EveryUnitConvertsAsItsDefinitionSays) {
  for (const UnitCase& c : kCases) {
    const auto value = parse_quantity(c.text, c.si_unit);
    ASSERT_TRUE(value) << c.text << ": " << value.error();
    EXPECT_NEAR(*value, c.expected_si, kRelative * std::abs(c.expected_si)) << c.text;
  }
}

TEST(UnitTable, EveryUnitHasACaseAndIsDocumented) {
  std::set<std::string> tested;
  for (const UnitCase& c : kCases) {
    const std::string_view text = c.text;
    tested.emplace(text.substr(text.find(' ') + 1));
  }
  const std::string reference = read_text_file(std::string(GRAINCAL_SOURCE_DIR) + "/docs/job-reference.md");
  for (const UnitInfo& unit : unit_table()) {
    EXPECT_TRUE(tested.count(std::string(unit.symbol))) << unit.symbol << " has no case in kCases";
    EXPECT_NE(reference.find(fmt::format("`{}`", unit.symbol)), std::string::npos)
        << unit.symbol << " is not in docs/job-reference.md";
  }
}

TEST(UnitTable, NumberFormsAndBadQuantities) {
  EXPECT_DOUBLE_EQ(*parse_quantity("80mm", "m"), 0.08);
  EXPECT_DOUBLE_EQ(*parse_quantity("  +1.5e1 mm ", "m"), 0.015);
  EXPECT_DOUBLE_EQ(*parse_quantity("-2 mm", "m"), -0.002);
  EXPECT_EQ(parse_quantity("10 MN", "N").error(), "unknown unit 'MN' in \"10 MN\" (units of N: N, mN, kN, daN, lbf, kgf)");
  EXPECT_EQ(parse_quantity("10 mm", "m/s").error(),
            "'mm' in \"10 mm\" is a unit of m, not of m/s (give one of m/s, mm/s, mm/min, m/min, in/min)");
  EXPECT_EQ(parse_quantity("10", "N").error(), "\"10\" has no unit (give one of N, mN, kN, daN, lbf, kgf, or write a plain number in N)");
  EXPECT_EQ(parse_quantity("mm", "m").error(), "\"mm\" is not a number with a unit (units of m: m, cm, mm, um, µm, in)");
  EXPECT_EQ(parse_quantity("10,5 mm", "m").error(), "unknown unit ',5 mm' in \"10,5 mm\" (units of m: m, cm, mm, um, µm, in)");
}

// Exports vary the case of a unit, but m (milli) and M (mega) are different prefixes.
TEST(UnitTable, CaseFoldingKeepsTheMilliMegaPrefix) {
  EXPECT_EQ(unit_to_si_any_case("KN", "N"), 1e3);
  EXPECT_EQ(unit_to_si_any_case("n", "N"), 1.0);
  EXPECT_EQ(unit_to_si_any_case("MPA", "Pa"), 1e6);
  EXPECT_EQ(unit_to_si_any_case("MIN", "s"), 60.0);   // no prefix: minutes
  EXPECT_EQ(unit_to_si_any_case("Mm/Min", "m/s"), std::nullopt);
  EXPECT_EQ(unit_to_si_any_case("mm/Min", "m/s"), 1e-3 / 60);
  EXPECT_EQ(unit_to_si_any_case("MN", "N"), std::nullopt);
  EXPECT_EQ(unit_to_si_any_case("mpa", "Pa"), std::nullopt);
  EXPECT_EQ(unit_differing_in_prefix_case("MN", "N"), "mN");
  EXPECT_EQ(unit_differing_in_prefix_case("mpa", "Pa"), "MPa");
  EXPECT_EQ(unit_differing_in_prefix_case("KN", "N"), std::nullopt);
}

TEST(UnitTable, AFieldsNameCarriesItsUnit) {
  EXPECT_EQ(si_unit_of_field("loading_speed_m_s"), "m/s");
  EXPECT_EQ(si_unit_of_field("fill_height_m"), "m");
  EXPECT_EQ(si_unit_of_field("settle_time_s"), "s");
  EXPECT_EQ(si_unit_of_field("target_force_n"), "N");
  EXPECT_EQ(si_unit_of_field("shear_modulus_pa"), "Pa");
  EXPECT_EQ(si_unit_of_field("sample_mass_kg"), "kg");
  EXPECT_EQ(si_unit_of_field("density_kg_m3"), "kg/m3");
  EXPECT_EQ(si_unit_of_field("cohesion_energy_density_j_m3"), "J/m3");
  EXPECT_EQ(si_unit_of_field("compliance_m_per_n"), "m/N");
  EXPECT_EQ(si_unit_of_field("kinetic_energy_settled_j_per_particle"), "J");
  EXPECT_EQ(si_unit_of_field("static_friction"), std::nullopt);
  EXPECT_EQ(si_unit_of_field("max_evaluations"), std::nullopt);
}

TEST(UnitsInFiles, AJobWithUnitsReadsAsTheSameJobInSiNumbers) {
  const CalibrationJob si = load_job_file(kDir + "good_job.toml");
  const CalibrationJob units = load_job_file(kDir + "job_with_units.toml");
  const Scenario& a = si.tests[0].scenario;
  const Scenario& b = units.tests[0].scenario;
  EXPECT_DOUBLE_EQ(b.apparatus.diameter_m, a.apparatus.diameter_m);
  EXPECT_DOUBLE_EQ(b.apparatus.height_m, a.apparatus.height_m);
  EXPECT_DOUBLE_EQ(b.apparatus.fill_height_m, a.apparatus.fill_height_m);
  EXPECT_DOUBLE_EQ(b.protocol.preload_force_n, a.protocol.preload_force_n);
  // 25 and 500 mm/min; good_job.toml writes them rounded to 6 digits.
  EXPECT_NEAR(b.protocol.preload_speed_m_s, a.protocol.preload_speed_m_s, 1e-6 * a.protocol.preload_speed_m_s);
  EXPECT_NEAR(b.protocol.loading_speed_m_s, a.protocol.loading_speed_m_s, 1e-6 * a.protocol.loading_speed_m_s);
  EXPECT_DOUBLE_EQ(b.protocol.target_force_n, a.protocol.target_force_n);
  EXPECT_EQ(b.sizes.radius_m, a.sizes.radius_m);
  EXPECT_DOUBLE_EQ(b.numerics.output_interval_s, 2.5e-4);
  EXPECT_DOUBLE_EQ(b.numerics.fill.kinetic_energy_settled_j_per_particle, 1e-8);
  EXPECT_DOUBLE_EQ(b.sample_mass_kg, 0.2624);
  EXPECT_DOUBLE_EQ(b.material.particle.shear_modulus_pa, a.material.particle.shear_modulus_pa);
  EXPECT_DOUBLE_EQ(b.material.particle.density_kg_m3, a.material.particle.density_kg_m3);
  EXPECT_DOUBLE_EQ(b.material.wall.shear_modulus_pa, a.material.wall.shear_modulus_pa);
  EXPECT_DOUBLE_EQ(units.free[0].lower, si.free[0].lower);
  EXPECT_DOUBLE_EQ(units.free[0].upper, si.free[0].upper);
}

struct BadUnitCase {
  const char* file;
  const char* expected;  // after the file path
};

class BadUnit : public ::testing::TestWithParam<BadUnitCase> {};
TEST_P(BadUnit, NamesFileLineAndField) { EXPECT_EQ(job_error(GetParam().file), kDir + GetParam().file + GetParam().expected); }
INSTANTIATE_TEST_SUITE_P(
    Units, BadUnit,
    ::testing::Values(
        BadUnitCase{"job_unit_unknown.toml", ":13: field 'protocol.loading_speed_m_s': unknown unit 'mm/mn' in \"500 mm/mn\" "
                                             "(units of m/s: m/s, mm/s, mm/min, m/min, in/min)"},
        BadUnitCase{"job_unit_wrong_quantity.toml", ":13: field 'protocol.loading_speed_m_s': 'mm' in \"500 mm\" is a unit "
                                                    "of m, not of m/s (give one of m/s, mm/s, mm/min, m/min, in/min)"},
        BadUnitCase{"job_unit_missing.toml", ":12: field 'protocol.target_force_n': \"785\" has no unit (give one of N, mN, "
                                             "kN, daN, lbf, kgf, or write a plain number in N)"},
        BadUnitCase{"job_unit_on_dimensionless.toml",
                    ":34: field 'free[1].upper': expected a number (this field has no unit, so no unit string)"},
        BadUnitCase{"job_unit_in_array.toml", ":18: field 'particles.radius_m': 'kg' in \"4 kg\" is a unit of kg, not of m "
                                              "(give one of m, cm, mm, um, µm, in)"},
        BadUnitCase{"job_unit_free_bound.toml", ":27: field 'free[0].lower': 'mm' in \"2 mm\" is a unit of m, not of Pa "
                                                "(give one of Pa, kPa, MPa, GPa, psi)"}));

TEST(UnitsOnTheCommandLine, CalibSynthSetTakesAQuantityInTheTargetsUnit) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "graincal_synth_units";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string scenario = std::string(GRAINCAL_TEST_DATA) + "/ci_scale/scenario.toml";
  const auto synth = [&](const std::string& set) {
    const std::string command = fmt::format("{} synth {} --engine native --no-noise --seed 7 --work {}/runs --out {}/x.csv "
                                            "--set '{}' > {}/out.log 2>&1",
                                            GRAINCAL_CALIB_EXE, scenario, dir.string(), dir.string(), set, dir.string());
    return std::system(command.c_str());
  };
  ASSERT_EQ(synth("particle.shear_modulus_pa=15 MPa"), 0) << read_text_file(dir / "out.log");
  EXPECT_NE(read_text_file(dir / "x.csv").find("G=1.5e+07 Pa"), std::string::npos);
  EXPECT_NE(synth("particle_particle.static_friction=0.45 N"), 0);
  EXPECT_EQ(read_text_file(dir / "out.log"), "error: --set 'particle_particle.static_friction=0.45 N': '0.45 N' is not a number\n");
  EXPECT_NE(synth("particle.shear_modulus_pa=15 MN"), 0);
  EXPECT_EQ(read_text_file(dir / "out.log"),
            "error: --set 'particle.shear_modulus_pa=15 MN': '15 MN' is not a number (unknown unit 'MN' in \"15 MN\" "
            "(units of Pa: Pa, kPa, MPa, GPa, psi))\n");
}
