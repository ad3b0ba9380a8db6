// The [sensitivity] section of a job file: values read, and the exact file:line:field texts
// of bad input (a typo must never fall back to a default silently).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/error.hpp"
#include "io/config.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

// A minimal valid job (lines 1-28) followed by the given [sensitivity] lines, from line 29.
fs::path write_job(const std::string& name, const std::string& sensitivity) {
  const fs::path dir = fs::temp_directory_path() / "graincal_sensitivity_config";
  fs::create_directories(dir);
  const fs::path path = dir / (name + ".toml");
  std::ofstream out(path);
  out << "name = 'config'\n"                                                              // 1
      << "material = '" << GRAINCAL_SOURCE_DIR << "/data/materials/sunflower.toml'\n"    // 2
      << "[apparatus]\ndiameter_m = 0.04\nheight_m = 0.08\nfill_height_m = 0.04\n"        // 3-6
      << "[protocol]\npreload_force_n = 5\npreload_speed_m_s = 4e-4\ntarget_force_n = 100\n"  // 7-10
      << "loading_speed_m_s = 8e-3\nend_force_n = 2\n"                                    // 11-12
      << "[particles]\ndistribution = 'discrete'\nradius_m = [0.004]\nmass_fraction = [1]\n"  // 13-16
      << "[[test]]\nname = 'd40'\nmeasurement = '" << GRAINCAL_TEST_DATA << "/instron/basic.csv'\n"  // 17-19
      << "[[free]]\nname = 'shear_modulus_pa'\nlower = 2e6\nupper = 60e6\nscale = 'log'\n"  // 20-24
      << "[[free]]\nname = 'static_friction'\nlower = 0.1\nupper = 0.9\n"                 // 25-28
      << sensitivity;                                                                      // 29-
  return path;
}

std::string error_of(const std::string& name, const std::string& sensitivity) {
  const fs::path path = write_job(name, sensitivity);
  try {
    load_job_file(path);
  } catch (const ConfigError& e) {
    const std::string text = e.what();
    const std::string prefix = path.string() + ":";
    return text.rfind(prefix, 0) == 0 ? text.substr(prefix.size()) : "no file prefix: " + text;
  }
  return "no error";
}

}  // namespace

TEST(SensitivityConfig, ReadsMorrisAndDefaults) {
  const auto job = load_job_file(write_job("morris", "[sensitivity]\nmethod = 'morris'\ntrajectories = 6\nlevels = 6\n"
                                                     "observables = ['nrmse', 'porosity']\nseed = 7\n"));
  ASSERT_TRUE(job.sensitivity.has_value());
  EXPECT_EQ(job.sensitivity->method, "morris");
  EXPECT_EQ(job.sensitivity->trajectories, 6u);
  EXPECT_EQ(job.sensitivity->levels, 6u);
  EXPECT_EQ(job.sensitivity->seed, 7u);
  EXPECT_EQ(job.sensitivity->observables, (std::vector<std::string>{"nrmse", "porosity"}));
  EXPECT_EQ(job.sensitivity->base_samples, 16u);  // untouched default
  EXPECT_FALSE(load_job_file(write_job("none", "")).sensitivity.has_value());
}

TEST(SensitivityConfig, ReadsGridAxesAndPoints) {
  const auto axes = load_job_file(write_job("axes", "[sensitivity]\nmethod = 'grid'\naxes = [9, 3]\n"));
  EXPECT_EQ(axes.sensitivity->axes, (std::vector<std::size_t>{9, 3}));
  const auto points =
      load_job_file(write_job("points", "[sensitivity]\nmethod = 'grid'\npoints = [[11e6, 0.5], [3e6, 0.2]]\n"));
  ASSERT_EQ(points.sensitivity->points.size(), 2u);
  EXPECT_DOUBLE_EQ(points.sensitivity->points[1][0], 3e6);
  EXPECT_DOUBLE_EQ(points.sensitivity->points[1][1], 0.2);
  // A point may carry units, each parameter in the unit of what it sets.
  const auto units =
      load_job_file(write_job("units", "[sensitivity]\nmethod = 'grid'\npoints = [['11 MPa', 0.5], ['3000 kPa', 0.2]]\n"));
  EXPECT_DOUBLE_EQ(units.sensitivity->points[0][0], 11e6);
  EXPECT_DOUBLE_EQ(units.sensitivity->points[1][0], 3e6);
}

TEST(SensitivityConfig, ExactErrorTexts) {
  struct Case {
    const char* name;
    const char* sensitivity;  // from line 29
    const char* error;        // after "<file>:"
  };
  const Case cases[] = {
      {"method", "[sensitivity]\nmethod = 'fast99'\n",
       "30: field 'sensitivity.method': 'fast99' is not one of oat, morris, sobol, grid, profile"},
      {"nomethod", "[sensitivity]\nlevels = 4\n",
       "29: field 'sensitivity.method': missing"},
      {"odd", "[sensitivity]\nmethod = 'morris'\nlevels = 5\n",
       "31: field 'sensitivity.levels': must be even (Morris 1991), got 5"},
      {"float", "[sensitivity]\nmethod = 'morris'\ntrajectories = 2.5\n",
       "31: field 'sensitivity.trajectories': expected an integer"},
      {"few", "[sensitivity]\nmethod = 'morris'\ntrajectories = 1\n",
       "31: field 'sensitivity.trajectories': must be in [2, 10000], got 1"},
      {"pow2", "[sensitivity]\nmethod = 'sobol'\nbase_samples = 12\n",
       "31: field 'sensitivity.base_samples': must be a power of two (keeps the Sobol sequence balanced), got 12"},
      {"other", "[sensitivity]\nmethod = 'sobol'\ntrajectories = 4\n",
       "31: field 'sensitivity.trajectories': does not apply to method 'sobol'"},
      {"typo", "[sensitivity]\nmethod = 'sobol'\nbootstraps = 4\n",
       "31: field 'sensitivity.bootstraps': unknown field"},
      {"obs", "[sensitivity]\nmethod = 'oat'\nobservables = ['nrmse', 'stiffness']\n",
       "31: field 'sensitivity.observables': unknown observable 'stiffness' (known: nrmse, peak_displacement_m, "
       "peak_strain_at_target, secant_modulus_pa, unloading_modulus_pa, incremental_modulus_pa, residual_strain_at_end, "
       "hysteresis_area_j, lateral_ratio_k, base_piston_ratio_at_peak, porosity, bulk_density_kg_m3)"},
      {"noobs", "[sensitivity]\nmethod = 'oat'\nobservables = []\n",
       "31: field 'sensitivity.observables': must not be empty"},
      {"axes", "[sensitivity]\nmethod = 'grid'\naxes = [9, 3, 2]\n",
       "31: field 'sensitivity.axes': expected one level count per [[free]] parameter (2)"},
      {"axis0", "[sensitivity]\nmethod = 'grid'\naxes = [9, 0]\n",
       "31: field 'sensitivity.axes': level counts are integers 1..1000"},
      {"both", "[sensitivity]\nmethod = 'grid'\naxes = [9, 3]\npoints = [[11e6, 0.5]]\n",
       "31: field 'sensitivity.axes': give either axes or points"},
      {"outside", "[sensitivity]\nmethod = 'grid'\npoints = [[11e6, 0.5],\n  [1e6, 0.5]]\n",
       "32: field 'sensitivity.points': shear_modulus_pa = 1000000 lies outside [2000000, 60000000]"},
      {"center", "[sensitivity]\nmethod = 'profile'\ncenter = [11e6]\n",
       "31: field 'sensitivity.center': expected one number per [[free]] parameter (2)"},
      {"center_unit", "[sensitivity]\nmethod = 'profile'\ncenter = ['11 mm', 0.5]\n",
       "31: field 'sensitivity.center': 'mm' in \"11 mm\" is a unit of m, not of Pa (give one of Pa, kPa, MPa, GPa, psi)"},
      {"center_dimensionless", "[sensitivity]\nmethod = 'profile'\ncenter = [11e6, '0.5 N']\n",
       "31: field 'sensitivity.center': static_friction has no unit, so no unit string"},
  };
  for (const Case& c : cases) EXPECT_EQ(error_of(c.name, c.sensitivity), c.error) << c.name;
}
