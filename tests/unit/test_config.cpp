// Bad-input classes of the TOML files: each asserts the exact message, which names the
// file, the line and the field.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/error.hpp"
#include "io/config.hpp"
#include "liggghts/deck_writer.hpp"

using namespace graincal;

namespace {

const std::string kDir = std::string(GRAINCAL_TEST_DATA) + "/config/";

// The ConfigError text that loading the data file gives, or "no error".
template <class Load>
std::string error_of(Load load, const std::string& name) {
  try {
    load(kDir + name);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

std::string job_error(const std::string& name) {
  return error_of([](const std::string& f) { load_job_file(f); }, name);
}

std::string material_error(const std::string& name) {
  return error_of([](const std::string& f) { load_material_file(f); }, name);
}

}  // namespace

TEST(Config, GoodJobLoadsWithSiValuesAndDefaults) {
  const CalibrationJob job = load_job_file(kDir + "good_job.toml");
  EXPECT_EQ(job.name, "config-test");
  ASSERT_EQ(job.tests.size(), 1u);
  EXPECT_DOUBLE_EQ(job.tests[0].scenario.material.particle.shear_modulus_pa, 11e6);
  EXPECT_DOUBLE_EQ(job.tests[0].scenario.protocol.unloading_speed_m_s, 8.33333e-3);  // defaults to loading speed
  ASSERT_EQ(job.free.size(), 2u);
  EXPECT_EQ(job.free[0].targets, std::vector<std::string>{"particle.shear_modulus_pa"});
  EXPECT_NEAR(job.free[0].start, std::sqrt(2e6 * 60e6), 1e-3);  // geometric middle of a log range
  EXPECT_EQ(job.optimizer.algorithm, "lm");
  EXPECT_TRUE(job.diagnosis.variant_tests);  // the decisive-test stage simulates variants unless told not to
  // Mass fractions are normalised.
  EXPECT_DOUBLE_EQ(job.tests[0].scenario.sizes.mass_fraction[0], 0.5);
}

struct BadCase {
  const char* file;
  const char* expected;  // after the file path
};

class BadMaterial : public ::testing::TestWithParam<BadCase> {};
TEST_P(BadMaterial, NamesFileLineAndField) {
  EXPECT_EQ(material_error(GetParam().file), kDir + GetParam().file + GetParam().expected);
}
INSTANTIATE_TEST_SUITE_P(
    Config, BadMaterial,
    ::testing::Values(BadCase{"material_unknown_field.toml", ":5: field 'particle.shear_modulus': unknown field"},
                      BadCase{"material_missing_field.toml", ":4: field 'particle.shear_modulus_pa': missing"},
                      BadCase{"material_wrong_type.toml", ":7: field 'particle.density_kg_m3': \"heavy\" is not a number with a unit (units of kg/m3: kg/m3, kg/m^3, g/cm3, g/cm^3)"},
                      BadCase{"material_out_of_range.toml",
                              ":6: field 'particle.poisson_ratio': must be in [0, 0.5], got 0.7"},
                      BadCase{"material_syntax.toml", ":16: Error while parsing value: could not determine value type"},
                      BadCase{"no_such_file.toml", ": file not found"}));

class BadJob : public ::testing::TestWithParam<BadCase> {};
TEST_P(BadJob, NamesFileLineAndField) { EXPECT_EQ(job_error(GetParam().file), kDir + GetParam().file + GetParam().expected); }
INSTANTIATE_TEST_SUITE_P(
    Config, BadJob,
    ::testing::Values(
        BadCase{"job_unknown_target.toml",
                ":33: field 'free[1].targets': unknown target 'particle.colour' (known: cohesion_energy_density_j_m3, compliance_m_per_n, contact_plasticity_ratio, "
                "particle.density_kg_m3, particle.poisson_ratio, particle.shear_modulus_pa, particle_particle.restitution, "
                "particle_particle.rolling_friction, particle_particle.static_friction, particle_wall.restitution, "
                "particle_wall.rolling_friction, particle_wall.static_friction)"},
        BadCase{"job_bounds.toml", ":34: field 'free[1].upper': must exceed lower"},
        BadCase{"job_log_lower.toml", ":27: field 'free[0].lower': a log-scaled parameter needs lower > 0"},
        BadCase{"job_start_outside.toml", ":35: field 'free[1].start': must lie within [lower, upper]"},
        BadCase{"job_algorithm.toml",
                ":37: field 'optimizer.algorithm': 'simplex' is not one of lm, regression, bobyqa, neldermead, sbplx, cobyla, "
                "crs2, isres, direct"},
        BadCase{"job_variant_tests_type.toml", ":37: field 'diagnosis.variant_tests': expected true or false"},
        BadCase{"job_weighed_and_sample_mass.toml",
                ":25: field 'test[0].weighed_mass_kg': is the mass of a levelled bed; this test is filled by its sample_mass_kg, "
                "which gives the bulk density already"},
        BadCase{"job_diagnosis_algorithm.toml", ":37: field 'diagnosis.algorithm': 'nelder-mead' is not one of lm, regression"},
        BadCase{"job_pour_drop_negative.toml", ":37: field 'numerics.fill.pour_drop_height_m': must be in [0, 5], got -0.3"},
        BadCase{"job_no_test.toml", ":1: field 'test': at least one [[test]] with a measurement is needed"},
        BadCase{"job_fill_too_high.toml", ":7: field 'apparatus.fill_height_m': 0.09 m exceeds the cylinder height 0.08 m"},
        BadCase{"job_target_below_preload.toml", ":12: field 'protocol.target_force_n': must exceed preload_force_n"},
        BadCase{"job_missing_section.toml", ":1: field 'particles': missing section"},
        BadCase{"job_fraction_count.toml", ":19: field 'particles.mass_fraction': needs one entry per radius"},
        BadCase{"job_clump_aspect.toml", ":20: field 'particles.clump_aspect_ratio': must be in [1, 2.9], got 3.5"},
        BadCase{"job_lateral_ratio.toml", ":24: field 'test[0].lateral_pressure_ratio': must be in [0.01, 2], got 3.2"},
        BadCase{"job_base_ratio.toml", ":24: field 'test[0].base_to_piston_ratio': must be in [0.01, 1], got 61"}));

TEST(Config, BadMeasurementInAJobReportsTheCsvLine) {
  const std::string message = job_error("job_bad_measurement.toml");
  EXPECT_EQ(message, kDir + "../instron/error_not_a_number.csv:5: field 'Load (N)': cannot read 'abc' as a number");
}

TEST(DeckWhitelist, UserTextThatCouldRunCommandsNeverReachesADeck) {
  // LIGGGHTS has a `shell` command: a name like this must be refused, not written.
  try {
    liggghts::checked_identifier("x\nshell rm -rf /", "material.name");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              "field 'material.name': 'x\nshell rm -rf /' is not allowed in a LIGGGHTS deck (only letters, digits, '_', "
              "'.', '-', at most 64 characters)");
  }
  EXPECT_EQ(liggghts::checked_identifier("sunflower_2024-v1.2", "material.name"), "sunflower_2024-v1.2");
  EXPECT_THROW(liggghts::number(std::nan(""), "protocol.target_force_n"), ConfigError);
  EXPECT_EQ(liggghts::number(0.1, "x"), "0.10000000000000001");  // full precision, round-trips
}
