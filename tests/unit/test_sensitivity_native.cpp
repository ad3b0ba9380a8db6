// CI-scale sensitivity studies on the native engine (40 mm cylinder, ~100 grains, the
// tests/data/ci_scale scenario), run end to end through load_job_file and run_sensitivity,
// as `calib sensitivity` does. The "measurement" is a native run at the sunflower values
// (G = 11 MPa, mu_s = 0.6) on packing seed 101, which no study uses (as with real data).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "evaluate/engines.hpp"
#include "core/text_file.hpp"
#include "evaluate/evaluator.hpp"
#include "report/sensitivity_report.hpp"
#include "analysis/synthetic.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

const fs::path& work_dir() {
  static const fs::path dir = [] {
    // One folder per test: ctest runs the tests of this file in parallel processes, and one
    // clearing a shared folder removed another's outputs mid-test.
    const fs::path d = fs::temp_directory_path() /
                       (std::string("graincal_sensitivity_native_") +
                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(d);  // fresh: the timings below include every simulation
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

// The measured curve: the CI scenario at its material's values, packing seed 101, clean.
const fs::path& truth_csv() {
  static const fs::path path = [] {
    Scenario s = load_scenario_file(fs::path(GRAINCAL_TEST_DATA) / "ci_scale" / "scenario.toml");
    s.packing_seed = 101;
    const auto engine = make_engine("native", 1, work_dir() / "truth");
    Evaluator evaluator(*engine, work_dir() / "truth", 1);
    const auto outcome = evaluator.run_all({s}).front();
    if (!outcome.result) throw std::runtime_error("truth run failed: " + outcome.result.error().message);
    const fs::path csv = work_dir() / "truth.csv";
    write_instron_csv(csv, laboratory_curve(*outcome.result, s), {{"Synthetic", "yes"}});
    return csv;
  }();
  return path;
}

// A job: the CI scenario's sections, native engine, one simulation at a time (one core),
// the given seeds, [[free]] parameters and [sensitivity] section. Seeds start at 2: the native
// random fill cannot place every grain of this scenario with seed 1 ("native fill: cannot
// place a particle"), while 2-5 and 101 fill (measured with `calib run --engine native`).
CalibrationJob make_job(const std::string& name, const std::string& seeds, const std::string& free_and_sensitivity) {
  std::string scenario = read_text_file(fs::path(GRAINCAL_TEST_DATA) / "ci_scale" / "scenario.toml");
  const std::string material_line = "material = \"../../../data/materials/sunflower.toml\"";
  scenario.replace(scenario.find(material_line), material_line.size(),
                   std::string("material = \"") + GRAINCAL_SOURCE_DIR + "/data/materials/sunflower.toml\"");
  scenario.replace(scenario.find("[numerics]\n"), 11, "[numerics]\npacking_seeds = " + seeds + "\n");
  const fs::path path = work_dir() / (name + ".toml");
  std::ofstream(path) << "name = '" << name << "'\nengine = 'native'\nparallel_runs = 1\nrun_dir = '"
                      << (work_dir() / "runs").string() << "'\n"
                      << scenario << "\n[[test]]\nname = 'd40'\nmeasurement = '" << truth_csv().string() << "'\n"
                      << free_and_sensitivity;
  return load_job_file(path);
}

const char* kGAndFriction =
    "[[free]]\nname = 'shear_modulus_pa'\nlower = 2e6\nupper = 60e6\nscale = 'log'\n"
    "[[free]]\nname = 'static_friction'\nlower = 0.1\nupper = 0.9\n";

struct Timed {
  SensitivityReport report;
  double seconds = 0;
};

Timed run(const CalibrationJob& job) {
  const auto engine = make_engine(job.engine, job.mpi_ranks, job.run_dir);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs);
  std::ostringstream quiet;
  ProgressBoard board(quiet);
  const auto start = std::chrono::steady_clock::now();
  Timed t{run_sensitivity(job, evaluator, board), 0};
  t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return t;
}

std::size_t column(const SensitivityReport& r, const std::string& name) {
  for (std::size_t j = 0; j < r.columns.size(); ++j)
    if (r.columns[j].name == name) return j;
  throw std::runtime_error("no column " + name);
}

const Timed& morris_run() {
  static const Timed t = run(make_job("morris", "[2]",
                                      std::string(kGAndFriction) +
                                          "[sensitivity]\nmethod = 'morris'\ntrajectories = 3\nlevels = 4\nseed = 3\n"
                                          "observables = ['nrmse', 'secant_modulus_pa', 'peak_strain_at_target', 'porosity']\n"));
  return t;
}

}  // namespace

TEST(SensitivityNative, MorrisRanksShearModulusFirstForStiffness) {
  const Timed& t = morris_run();
  const SensitivityReport& r = t.report;
  ASSERT_TRUE(r.morris.has_value());
  EXPECT_EQ(r.points.size(), 3u * (2 + 1));  // r (k + 1)
  for (const auto& p : r.points) EXPECT_FALSE(p.failed);
  const std::size_t secant = column(r, "secant_modulus_pa"), strain = column(r, "peak_strain_at_target");
  // Hertz: at a fixed force the contact overlaps scale as E^(-2/3), so over the G bounds
  // (x30) the bed's secant modulus changes by about 30^(2/3) = 9.7; friction over 0.1..0.9
  // changes it by rearrangement only. Stiffer grains: higher modulus, smaller strain.
  EXPECT_GT(r.morris->mu[0][secant], 0);
  EXPECT_LT(r.morris->mu[0][strain], 0);
  EXPECT_GT(r.morris->mu_star[0][secant], r.morris->mu_star[1][secant]);
  EXPECT_GT(r.morris->mu_star[0][strain], r.morris->mu_star[1][strain]);
  // The fill uses the reference material (the default): every point compresses the same
  // packing, so the packing observable cannot move at all, to the last bit.
  EXPECT_FALSE(r.packing_varies);
  EXPECT_EQ(r.morris->mu_star[1][column(r, "porosity")], 0.0);
  std::cout << "[ timing ] Morris, 9 points x 1 seed: " << t.seconds << " s\n";
}

// Fails today: mu*(G) on porosity is 0.0156 per range, because the native kernel fills with
// the candidate's time step (src/native/oedometer.cpp:47 builds the simulation with
// timestep_s(s), not fill_timestep_s(s)), so the "reference" packing still depends on G.
// Enable once the native fill uses fill_timestep_s.
TEST(SensitivityNative, ReferenceFillIsIndependentOfShearModulus) {
  const SensitivityReport& r = morris_run().report;
  EXPECT_EQ(r.morris->mu_star[0][column(r, "porosity")], 0.0);
}

TEST(SensitivityNative, MorrisOutputsSplitPackingFromCompression) {
  const fs::path out = work_dir() / "morris_out";
  write_sensitivity_outputs(morris_run().report, out);
  const std::string compression = read_text_file(out / "morris_compression.csv");
  const std::string packing = read_text_file(out / "morris_packing.csv");
  EXPECT_EQ(compression.rfind("parameter,observable,mu,mu_star,sigma\n", 0), 0u);
  EXPECT_NE(compression.find("shear_modulus_pa,secant_modulus_pa,"), std::string::npos);
  EXPECT_EQ(compression.find("porosity"), std::string::npos);
  EXPECT_NE(packing.find("static_friction,porosity,0,0,0"), std::string::npos);
  EXPECT_EQ(packing.find("secant"), std::string::npos);
  const auto j = nlohmann::json::parse(read_text_file(out / "sensitivity.json"));
  EXPECT_EQ(j["packing_varies_with_parameters"], false);
  EXPECT_TRUE(j.contains("compression") && j.contains("packing"));
}

TEST(SensitivityNative, SobolTotalIndexOfShearModulusDominatesWithIntervals) {
  const Timed t = run(make_job("sobol", "[2]",
                               std::string(kGAndFriction) +
                                   "[sensitivity]\nmethod = 'sobol'\nbase_samples = 8\nbootstrap = 200\nseed = 2\n"
                                   "observables = ['secant_modulus_pa', 'peak_strain_at_target']\n"));
  const SensitivityReport& r = t.report;
  ASSERT_TRUE(r.sobol.has_value());
  EXPECT_EQ(r.points.size(), 8u * (2 + 2));  // n (k + 2)
  for (std::size_t j = 0; j < 2; ++j) {
    const SobolIndices& s = r.sobol->per_observable[j];
    // See the Morris test: G moves the stiffness ~10x over its bounds, friction far less,
    // so G carries most of the variance (S_T(G) > 0.5) even with 8 base samples.
    EXPECT_GT(s.total[0], 0.5) << r.columns[j].name;
    EXPECT_GT(s.total[0], s.total[1]) << r.columns[j].name;
    for (std::size_t i = 0; i < 2; ++i) {
      // Percentile intervals from 200 resamples: finite, ordered and of non-zero width with n = 8.
      EXPECT_TRUE(std::isfinite(s.total_ci[i].low) && std::isfinite(s.total_ci[i].high));
      EXPECT_LT(s.total_ci[i].low, s.total_ci[i].high);
      EXPECT_LT(s.first_order_ci[i].low, s.first_order_ci[i].high);
    }
  }
  const fs::path out = work_dir() / "sobol_out";
  write_sensitivity_outputs(r, out);
  EXPECT_EQ(read_text_file(out / "sobol_compression.csv")
                .rfind("parameter,observable,first_order,first_order_low,first_order_high,total,total_low,total_high\n", 0),
            0u);
  std::cout << "[ timing ] Sobol, 32 points x 1 seed: " << t.seconds << " s\n";
}

TEST(SensitivityNative, ProfileFlagsAParameterTheOedometerIgnores) {
  // particle_wall.rolling_friction resists rolling on the side wall only; the piston curve
  // of a confined bed barely feels it. Its [[free]] range is that of the others' scale.
  const Timed t = run(make_job("profile", "[2, 3]",
                               std::string(kGAndFriction) +
                                   "[[free]]\nname = 'wall_rolling_friction'\ntargets = ['particle_wall.rolling_friction']\n"
                                   "lower = 0.0\nupper = 0.02\nstart = 0.01\n"
                                   "[sensitivity]\nmethod = 'profile'\ncenter = [11e6, 0.6, 0.01]\nprofile_points = 3\n"
                                   "observables = ['nrmse']\n"));
  const SensitivityReport& r = t.report;
  ASSERT_TRUE(r.identifiability.has_value());
  const IdentifiabilityResult& id = *r.identifiability;
  std::cout << "[ identifiability ] eigenvalues " << id.eigenvalues.transpose() << ", condition "
            << id.condition_number << "\n";
  for (std::size_t p = 0; p < 3; ++p)
    std::cout << "[ identifiability ] " << r.parameters[p] << " se(unit) " << id.standard_error(static_cast<Eigen::Index>(p))
              << (id.parameters[p].identifiable ? " identifiable" : " FLAGGED: " + id.parameters[p].reason) << "\n";
  // The Fisher analysis flags the ignored parameter: its 95 % half-width exceeds a quarter
  // of its bounds range (the flag's threshold). At this scale (~100 grains, 2 seeds, the
  // measurement on another packing) it flags G and mu_s as well (measured: half-widths 0.92
  // and 0.84 of the unit range): the finite-difference Jacobian (step 0.03) carries the
  // contact-network noise, so this test asserts no Fisher verdict on G.
  EXPECT_FALSE(id.parameters[2].identifiable);
  EXPECT_GT(id.parameters[2].half_width_95, 0.25);
  ASSERT_EQ(r.profiles.size(), 3u);
  write_sensitivity_outputs(r, work_dir() / "profile_out");
  // The profile over the whole bounds range sees what the local Jacobian misses: chi^2 rises
  // above min + 3.84 (the chi^2(1) 95 % quantile) on both sides of G, and the interval holds
  // the truth, while across the whole range of the ignored parameter it never does.
  const ProfileReport& g = r.profiles[0];
  const ProfileReport& ignored = r.profiles[2];
  EXPECT_TRUE(g.profile.lower_found && g.profile.upper_found);
  EXPECT_LT(g.lower_physical, 11e6);
  EXPECT_GT(g.upper_physical, 11e6);
  EXPECT_FALSE(ignored.profile.lower_found || ignored.profile.upper_found);
  std::cout << "[ timing ] profile, (1 + 6 + 9) points x 2 seeds: " << t.seconds << " s\n";
}
