// Compliance the way labs handle it: a blank run (piston on the empty base) is fitted and its
// frame travel subtracted from every test. A synthetic blank run with Instron noise gives the
// frame stiffness back within 2 %; a wrong blank file gets a clear error.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "analysis/synthetic.hpp"
#include "core/error.hpp"
#include "core/frame_compliance.hpp"
#include "core/text_file.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

const fs::path kLot = fs::path(GRAINCAL_TEST_DATA) / "bluehill";

// A blank run as an Instron records it: the frame's travel c F + toe (1 - exp(-F / F_toe))
// loading to `max_force_n` at 10 mm/min and back, then Instron noise at 500 Hz.
Curve blank_run(double compliance, double toe_m, double toe_force_n, double max_force_n, std::uint32_t seed) {
  FrameCompliance frame;
  frame.compliance_m_per_n = compliance;
  frame.toe_m = toe_m;
  frame.toe_force_n = toe_force_n;
  return add_instron_noise(blank_run_curve(frame, max_force_n, 10e-3 / 60), InstronNoise{}, seed);
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A job on the CI-scale lot's first specimen with `blank` as its apparatus's blank test.
fs::path job_with_blank(const fs::path& dir, const fs::path& blank) {
  const fs::path job = dir / "job.toml";
  std::ofstream(job) << fmt::format(R"(name = "blank-test"
material = "{}/../../../data/materials/sunflower.toml"

[apparatus]
diameter_m = "40 mm"
height_m = "40 mm"
fill_height_m = "40 mm"
blank_test = "{}"

[protocol]
preload_force_n = "5 N"
preload_speed_m_s = "500 mm/min"
target_force_n = "100 N"
loading_speed_m_s = "500 mm/min"
end_force_n = "2 N"

[particles]
distribution = "discrete"
radius_m = ["3.5 mm", "4.0 mm", "4.5 mm"]
mass_fraction = [0.3, 0.4, 0.3]

[[test]]
name = "s1"
measurement = "{}/specimen_1.csv"

[[free]]
name = "shear_modulus_pa"
lower = "2 MPa"
upper = "60 MPa"
scale = "log"
)",
                                    kLot.string(), blank.string(), kLot.string());
  return job;
}

std::string job_error(const fs::path& job) {
  try {
    load_job_file(job);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(BlankTest, ASyntheticBlankRunGivesTheFrameStiffnessWithinTwoPercent) {
  const fs::path dir = fresh_dir("graincal_blank_fit");
  // 0.25 mm/kN (a 4 kN/mm frame and load cell) with a 0.03 mm seating toe spent by ~30 N,
  // and a linear frame of 0.4 mm/kN; loads to 1 kN. 2 %: the noise (0.5 % of load, +-0.02 mm)
  // over ~400 loading points moves the slope by well under 1 % (measured: see the output).
  struct Case {
    double compliance, toe, toe_force;
  };
  for (const Case c : {Case{2.5e-7, 3e-5, 10.0}, Case{4e-7, 0.0, 0.0}}) {
    for (std::uint32_t seed : {1u, 2u, 3u}) {
      const fs::path file = dir / fmt::format("blank_{}.csv", seed);
      write_instron_csv(file, blank_run(c.compliance, c.toe, c.toe_force, 1000, seed), {{"Synthetic", "yes"}});
      const FrameCompliance frame = fit_blank_test(read_instron_csv(file).curve, file.string());
      std::cout << fmt::format("[ measured ] c {:.4g} -> {:.4g} m/N ({:+.2f} %), toe {:.3g} -> {:.3g} mm{}\n", c.compliance,
                               frame.compliance_m_per_n, 100 * (frame.compliance_m_per_n / c.compliance - 1), c.toe * 1e3,
                               frame.toe_m * 1e3, frame.with_toe ? "" : " (linear model)");
      EXPECT_NEAR(frame.compliance_m_per_n, c.compliance, 0.02 * c.compliance) << seed;
      // The frame's travel at the peak (what the subtraction removes), within the position
      // noise of +-0.02 mm: a toe of 0.03 mm is no larger than that noise, so its size is not
      // better known than it.
      const double expected_peak = c.compliance * 1000 + c.toe * (c.toe_force > 0 ? 1 - std::exp(-1000 / c.toe_force) : 0);
      EXPECT_NEAR(frame.travel_m(1000), expected_peak, 2e-5) << seed;
    }
  }
}

TEST(BlankTest, AJobSubtractsTheFrameFromEveryTest) {
  const fs::path dir = fresh_dir("graincal_blank_job");
  const fs::path blank = dir / "blank.csv";
  write_instron_csv(blank, blank_run(2.5e-7, 0, 0, 200, 7), {{"Synthetic", "yes"}});
  const CalibrationJob job = load_job_file(job_with_blank(dir, blank));
  const Curve raw = read_instron_csv(kLot / "specimen_1.csv").curve;
  ASSERT_TRUE(job.tests[0].frame.has_value());
  const FrameCompliance& frame = *job.tests[0].frame;
  ASSERT_EQ(job.tests[0].measured.size(), raw.size());
  for (std::size_t i = 0; i < raw.size(); i += 50)
    EXPECT_DOUBLE_EQ(job.tests[0].measured.displacement_m[i], raw.displacement_m[i] - frame.travel_m(raw.force_n[i]));
  EXPECT_EQ(job.tests[0].blank_test_path, blank);
}

TEST(BlankTest, AWrongBlankFileIsRefused) {
  const fs::path dir = fresh_dir("graincal_blank_wrong");
  // A grain curve given as the blank run: too soft.
  const fs::path grain = kLot / "specimen_2.csv";
  const fs::path job = job_with_blank(dir, grain);
  const Curve specimen = read_instron_csv(kLot / "specimen_1.csv").curve;
  const Branches b = split_branches(specimen, 5);
  const FrameCompliance soft = fit_blank_test(read_instron_csv(grain).curve, grain.string());
  EXPECT_EQ(job_error(job),
            fmt::format("{}:8: field 'apparatus.blank_test': too soft for a blank run: it travels {:.3g} mm from the preload "
                        "to {:.4g} N, against the specimen's {:.3g} mm in {} (a blank run is the piston on the empty base)",
                        job.string(), 1e3 * (soft.travel_m(b.peak_force_n) - soft.travel_m(5)), b.peak_force_n,
                        1e3 * b.peak_displacement_m, (kLot / "specimen_1.csv").string()));

  // Not monotonic: the travel falls back by 0.34 mm at 600 N while the load rises. The mean of
  // loading points 51-60 is 0.188 mm, of 61-70 (mean load 655 N) -0.078 mm.
  Curve back;
  for (int k = 0; k <= 100; ++k) {
    const double force = 10.0 * k;
    back.time_s.push_back(0.1 * k);
    back.force_n.push_back(force);
    back.displacement_m.push_back(k < 60 ? 4e-7 * force : 4e-7 * force - 1.0e-4 - 4e-7 * 600);
  }
  try {
    fit_blank_test(back, "back.csv");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "back.csv: not a blank test: the travel falls by 0.266 mm while the load rises to 655 N "
                                     "(a blank run only ever compresses the frame)");
  }

  // A blank run that stops far below the test's target.
  const fs::path short_blank = dir / "short.csv";
  write_instron_csv(short_blank, blank_run(2.5e-7, 0, 0, 30, 3), {{"Synthetic", "yes"}});
  EXPECT_EQ(job_error(job_with_blank(dir, short_blank)),
            fmt::format("{}:8: field 'apparatus.blank_test': the blank run reaches {:.4g} N, under half the test's target 100 N: "
                        "run it to the target",
                        (dir / "job.toml").string(),
                        fit_blank_test(read_instron_csv(short_blank).curve, short_blank.string()).max_force_n));
}
