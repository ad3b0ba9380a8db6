// calib init: a lot's Bluehill exports (three format variants) give one job that reads back
// with their apparatus, protocol and fill masses; disagreeing specimens and a missing header
// field get exact messages; and the written job runs `calib fit` unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/text_file.hpp"
#include "evaluate/checks.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"
#include "io/lab_header.hpp"
#include "study/job_init.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

const fs::path kLot = fs::path(GRAINCAL_SOURCE_DIR) / "data" / "examples" / "lab_lot";
const fs::path kCiLot = fs::path(GRAINCAL_TEST_DATA) / "bluehill";

std::vector<fs::path> specimens(const fs::path& folder) {
  return {folder / "specimen_1.csv", folder / "specimen_2.csv", folder / "specimen_3.csv"};
}

JobInitOptions options_for(const std::vector<fs::path>& files, const fs::path& job_file) {
  JobInitOptions o;
  o.measurements = files;
  o.material = "sunflower";
  o.job_file = job_file;
  o.name = "lot-test";
  o.radius_m = {3.5e-3, 4.0e-3, 4.5e-3};
  o.mass_fraction = {0.3, 0.4, 0.3};
  return o;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// A copy of `from` with one header line replaced (or removed when `with` is empty).
fs::path edited_copy(const fs::path& from, const fs::path& to, const std::string& line, const std::string& with) {
  std::string text = read_text_file(from);
  const auto at = text.find(line);
  EXPECT_NE(at, std::string::npos) << line;
  text.replace(at, line.size() + 1, with.empty() ? "" : with + "\n");
  std::ofstream(to) << text;
  return to;
}

std::string init_error(const JobInitOptions& o) {
  try {
    init_job(o);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(LabHeader, EveryFormatVariantGivesTheSameTest) {
  // Comma and decimal point in N; semicolon, decimal comma, kN and a units row; tab, units in
  // the values, compression negative.
  for (const auto& file : specimens(kLot)) {
    const LabHeader h = read_lab_header(read_instron_csv(file));
    EXPECT_DOUBLE_EQ(h.diameter_m->value_si, 0.1) << file;
    EXPECT_DOUBLE_EQ(h.fill_height_m->value_si, 0.08) << file;
    EXPECT_DOUBLE_EQ(h.preload_force_n->value_si, 20) << file;
    EXPECT_NEAR(h.test_speed_m_s->value_si, 10e-3 / 60, 1e-15) << file;
    EXPECT_DOUBLE_EQ(h.load_limit_n->value_si, 800) << file;
    EXPECT_DOUBLE_EQ(h.unload_end_n->value_si, 5) << file;
    EXPECT_DOUBLE_EQ(h.sample_rate_hz->value_si, 50) << file;
    EXPECT_FALSE(h.cylinder_height_m) << file;
    EXPECT_GT(h.fill_mass_kg->value_si, 0.2) << file;
  }
}

TEST(JobInit, TheLotGivesAJobThatReadsBackWithItsHeaders) {
  const fs::path dir = fresh_dir("graincal_job_init");
  const fs::path job_file = dir / "job.toml";
  const JobInit init = init_job(options_for(specimens(kLot), job_file));
  std::ofstream(job_file) << init.job_text;
  const CalibrationJob job = load_job_file(job_file);
  ASSERT_EQ(job.tests.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const LabHeader h = read_lab_header(read_instron_csv(specimens(kLot)[k]));
    const Scenario& s = job.tests[k].scenario;
    EXPECT_NEAR(s.sample_mass_kg, h.fill_mass_kg->value_si, 1e-12) << k;
    EXPECT_EQ(fs::weakly_canonical(job.tests[k].measurement_path), fs::weakly_canonical(specimens(kLot)[k]));
    EXPECT_DOUBLE_EQ(s.apparatus.diameter_m, 0.1);
    EXPECT_DOUBLE_EQ(s.apparatus.fill_height_m, 0.08);
    EXPECT_DOUBLE_EQ(s.apparatus.height_m, 0.08);  // no cylinder height in the exports: the fill height
    EXPECT_DOUBLE_EQ(s.protocol.preload_force_n, 20);
    EXPECT_DOUBLE_EQ(s.protocol.target_force_n, 800);
    EXPECT_DOUBLE_EQ(s.protocol.end_force_n, 5);
    EXPECT_NEAR(s.protocol.loading_speed_m_s, 10e-3 / 60, 1e-15);
    EXPECT_EQ(s.material.name, "sunflower");
  }
  // The speed-ups put the peak and the preload at the quasi-static target, within the
  // rounding to two significant digits (at most 10 % below).
  const Scenario& s = job.tests[0].scenario;
  const double area = 3.141592653589793 * 0.05 * 0.05;
  const double at_peak = inertial_number(s, s.protocol.loading_speed_m_s * s.numerics.piston_speedup, 0.08, 800 / area);
  const double at_preload = inertial_number(s, s.protocol.preload_speed_m_s * s.numerics.preload_speedup, 0.08, 20 / area);
  EXPECT_LE(at_peak, kInitInertialNumber);
  EXPECT_GT(at_peak, 0.9 * kInitInertialNumber);
  EXPECT_LE(at_preload, kInitInertialNumber);
  EXPECT_GT(at_preload, 0.9 * kInitInertialNumber);
  // Bounds a factor 5 around the material's 11 MPa, started at it.
  ASSERT_EQ(job.free.size(), 2u);
  EXPECT_NEAR(job.free[0].lower, 2.2e6, 1e-3);
  EXPECT_NEAR(job.free[0].upper, 55e6, 1e-3);
  EXPECT_NEAR(job.free[0].start, 11e6, 1e-3);
  EXPECT_EQ(job.free[1].name, "static_friction");
  // The notes say what the job took that the exports do not say.
  EXPECT_NE(init.job_text.find("# - the exports give no cylinder height"), std::string::npos);
}

TEST(JobInit, TwoSpecimensThatDisagreeAreNamed) {
  const fs::path dir = fresh_dir("graincal_job_init_disagree");
  auto files = specimens(kLot);
  files[2] = edited_copy(files[2], dir / "specimen_3.csv", "Preload\t20 N", "Preload\t25 N");
  const std::string first = files[0].string();
  const auto line = [&] {
    const LabHeader h = read_lab_header(read_instron_csv(files[2]));
    return h.preload_force_n->line;
  }();
  EXPECT_EQ(init_error(options_for(files, dir / "job.toml")),
            fmt::format("{}:{}: field 'Preload': 25 N differs from 20 in {}:{} ('Preload (N)'); the specimens of one lot "
                        "share apparatus and protocol: make one job per lot",
                        files[2].string(), line, first, read_lab_header(read_instron_csv(files[0])).preload_force_n->line));
}

TEST(JobInit, AMissingHeaderFieldIsAskedForByName) {
  const fs::path dir = fresh_dir("graincal_job_init_missing");
  auto files = specimens(kLot);
  const std::string mass_line = [&] {
    const LabHeader h = read_lab_header(read_instron_csv(files[0]));
    return fmt::format("\"{}\",\"{}\"", h.fill_mass_kg->label, h.fill_mass_kg->text);
  }();
  files[0] = edited_copy(files[0], dir / "specimen_1.csv", mass_line, "");
  EXPECT_EQ(init_error(options_for(files, dir / "job.toml")),
            fmt::format("{}: the header gives no fill mass (a line such as \"Fill mass (g)\",\"262.4\" above the column names, "
                        "or --fill-mass with one mass per export, such as --fill-mass \"262.4 g\" \"260.1 g\")",
                        files[0].string()));
}

TEST(JobInit, AnExportWithoutAHeaderIsAskedForEveryFieldAtOnce) {
  // A bare raw-data export: the column names and the rows only.
  const fs::path dir = fresh_dir("graincal_job_init_bare_export");
  const fs::path file = dir / "Specimen_RawData_1.csv";
  std::ofstream(file) << "\"Time\",\"Extension\",\"Load\"\n\"(sec)\",\"(mm)\",\"(N)\"\n0,0,0\n1,0.1,5\n2,0.2,12\n";
  EXPECT_EQ(init_error(options_for({file}, dir / "job.toml")),
            file.string() +
                ": the header gives no specimen diameter, fill height, fill mass, preload, test speed, load limit, unload end "
                "(lines such as \"Specimen diameter (mm)\",\"100\" above the column names, or: --header \"Specimen "
                "diameter=100 mm\"; --header \"Fill height=80 mm\"; --fill-mass with one mass per export, such as "
                "--fill-mass \"262.4 g\" \"260.1 g\"; --header \"Preload=20 N\"; --header \"Test speed=10 mm/min\"; "
                "--header \"Load limit=800 N\"; --header \"Unload end=5 N\")");
}

TEST(JobInit, WhatTheHeadersLackComesFromTheCommandLine) {
  // Exports without their diameter and fill-mass lines, with --header and --fill-mass, write the
  // job the full exports write, but for the comments that say where each value came from.
  const fs::path full_dir = fresh_dir("graincal_job_init_full"), bare_dir = fresh_dir("graincal_job_init_bare");
  const std::vector<std::pair<std::string, std::string>> lines{{"\"Specimen diameter (mm)\",\"40\"", "\"Fill mass (g)\",\"18.9\""},
                                                               {"\"Specimen diameter (mm)\";\"40\"", "\"Specimen mass (g)\";\"19,3\""},
                                                               {"Diameter\t40 mm", "Sample mass\t19.0 g"}};
  std::vector<fs::path> full, bare;
  for (std::size_t k = 0; k < 3; ++k) {
    const fs::path from = specimens(kCiLot)[k], name = from.filename();
    full.push_back(edited_copy(from, full_dir / name, lines[k].first, lines[k].first));
    edited_copy(from, bare_dir / name, lines[k].first, "");
    bare.push_back(edited_copy(bare_dir / name, bare_dir / name, lines[k].second, ""));
  }
  JobInitOptions with_lines = options_for(bare, bare_dir / "job.toml");
  with_lines.header_lines = {"Specimen diameter = 40 mm"};
  with_lines.fill_masses = {"18.9 g", "0.0193 kg", "19 g"};
  const auto without_comments = [](const std::string& text) {
    std::string out, line;
    std::istringstream in(text);
    while (std::getline(in, line)) out += line.substr(0, line.find('#')) + "\n";
    return out;
  };
  const std::string bare_job = init_job(with_lines).job_text;
  EXPECT_EQ(without_comments(bare_job), without_comments(init_job(options_for(full, full_dir / "job.toml")).job_text));
  EXPECT_NE(bare_job.find("diameter_m = \"40 mm\"          # --header 'Specimen diameter'\n"), std::string::npos) << bare_job;
  EXPECT_NE(bare_job.find("sample_mass_kg = \"19.3 g\"        # --fill-mass\n"), std::string::npos) << bare_job;

  with_lines.fill_masses.pop_back();
  EXPECT_EQ(init_error(with_lines), "calib init: --fill-mass gives 2 masses for 3 exports (one per export, in their order)");
  with_lines.fill_masses = {"18.9 g", "19.3 g", "19 mm"};
  EXPECT_EQ(init_error(with_lines), bare[2].string() + ": --header 'Fill mass=19 mm': 'mm' in \"19 mm\" is a unit of m, not of kg "
                                                       "(give one of kg, g, mg)");
  // A line the export gives too is a second one.
  JobInitOptions twice = options_for(full, full_dir / "job.toml");
  twice.header_lines = {"Diameter=40 mm"};
  EXPECT_EQ(init_error(twice), full[0].string() + ": --header 'Diameter=40 mm': a second specimen diameter (the first is "
                                                  "'Specimen diameter (mm)' on line 12)");
  twice.header_lines = {"Diameter 40 mm"};
  EXPECT_EQ(init_error(twice), "--header 'Diameter 40 mm': expected KEY=VALUE, such as \"Fill height=80 mm\"");
}

// Raw-data exports carry no method: without their test speed, load limit and unload end lines
// the lot's curves give them (the bundled lot: 10 mm/min, 800 N, 5 N), and the job says so.
TEST(JobInit, TheTestSpeedLoadLimitAndUnloadEndComeFromTheCurves) {
  const fs::path dir = fresh_dir("graincal_job_init_from_curves");
  std::vector<fs::path> files;
  for (const fs::path& from : specimens(kLot)) {
    // Each export spells its lines its own way ("Crosshead speed", ...): drop them by number.
    const LabHeader h = read_lab_header(read_instron_csv(from));
    const std::vector<std::size_t> drop{h.test_speed_m_s->line, h.load_limit_n->line, h.unload_end_n->line};
    std::istringstream in(read_text_file(from));
    std::string text;
    std::size_t number = 0;
    for (std::string line; std::getline(in, line);)
      if (std::find(drop.begin(), drop.end(), ++number) == drop.end()) text += line + "\n";
    files.push_back(dir / from.filename());
    std::ofstream(files.back()) << text;
  }
  const JobInit init = init_job(options_for(files, dir / "job.toml"));
  const auto value = [&](const std::string& key) {
    std::smatch m;
    EXPECT_TRUE(std::regex_search(init.job_text, m, std::regex(key + " = \"([0-9.e+-]+) (mm/min|N)\""))) << key;
    return std::stod(m[1]);
  };
  // Positions carry +-0.02 mm of noise over a travel of about 4 mm: the rate to well within 1 %.
  EXPECT_NEAR(value("loading_speed_m_s"), 10, 0.1);
  // The machine stops at the first sample at or above the limit; the load's noise (0.5 % of the
  // reading) puts the highest sample near the peak up to about two of its sigmas high: 1 %.
  EXPECT_GE(value("target_force_n"), 800 * 0.99);
  EXPECT_LT(value("target_force_n"), 800 * 1.01);
  EXPECT_NEAR(value("end_force_n"), 5, 0.05);
  EXPECT_NE(init.job_text.find("# the load limit (from the curves)"), std::string::npos) << init.job_text;
  EXPECT_NE(init.job_text.find("# - the exports give no test speed: the job takes "), std::string::npos) << init.job_text;
  // A curve that never comes down says nothing of the limit: it is asked for.
  const fs::path rising = dir / "rising.csv";
  std::string text = "\"Specimen diameter (mm)\",\"100\"\n\"Fill height (mm)\",\"80\"\n\"Fill mass (g)\",\"264\"\n"
                     "\"Preload (N)\",\"20\"\n\"Time (s)\",\"Extension (mm)\",\"Load (N)\"\n";
  for (int i = 0; i <= 10; ++i) text += fmt::format("{},{},{}\n", 6 * i, i, 80 * i);  // 10 mm/min to 800 N
  std::ofstream(rising) << text;
  EXPECT_EQ(init_error(options_for({rising}, dir / "job.toml")),
            rising.string() + ": the header gives no load limit, unload end (lines such as \"Load limit (N)\",\"800\" above the "
                              "column names, or: --header \"Load limit=800 N\"; --header \"Unload end=5 N\")");
}

TEST(JobInit, AHeaderUnitOfAnotherQuantityIsAnError) {
  const fs::path dir = fresh_dir("graincal_job_init_unit");
  const fs::path file = edited_copy(specimens(kLot)[0], dir / "specimen_1.csv", "\"Preload (N)\",\"20\"", "\"Preload (mm)\",\"20\"");
  try {
    read_lab_header(read_instron_csv(file));
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(": field 'Preload (mm)': 'mm' in \"20 mm\" is a unit of m, not of N (give one of N, mN, kN, daN, lbf, kgf)"),
              std::string::npos)
        << message;
  }
}

TEST(JobInit, TheWrittenJobRunsCalibFitUnchanged) {
  // The CI-scale lot (40 mm; tests/data/bluehill/lab_scenario.toml names how it was made).
  const fs::path dir = fresh_dir("graincal_job_init_fit");
  const fs::path job_file = dir / "job.toml";
  const std::string init = fmt::format("{} init {}/specimen_1.csv {}/specimen_2.csv {}/specimen_3.csv --material sunflower "
                                       "--radius-mm 3.5 4.0 4.5 --mass-fraction 0.3 0.4 0.3 --name ci-lot --out {} > {}/init.log",
                                       GRAINCAL_CALIB_EXE, kCiLot.string(), kCiLot.string(), kCiLot.string(),
                                       job_file.string(), dir.string());
  ASSERT_EQ(std::system(init.c_str()), 0) << read_text_file(dir / "init.log");
  // One optimizer evaluation keeps it short; the job file itself is used as written.
  const std::string fit = fmt::format("cd {} && {} fit job.toml --max-evaluations 1 > fit.log 2>&1", dir.string(),
                                      GRAINCAL_CALIB_EXE);
  ASSERT_EQ(std::system(fit.c_str()), 0) << read_text_file(dir / "fit.log");
  const fs::path result = dir / "runs" / "ci-lot" / "result" / "result.json";
  ASSERT_TRUE(fs::exists(result)) << read_text_file(dir / "fit.log");
  const std::string json = read_text_file(result);
  EXPECT_NE(json.find("\"specimen_3\""), std::string::npos);
}

TEST(JobInit, TheBundledLotsJobIsWhatInitWrites) {
  // data/examples/lab_lot/job.toml is calib init's output (its README gives the command).
  JobInitOptions o = options_for(specimens(kLot), kLot / "job.toml");
  o.name = "sunflower-lot";
  o.fill = "levelled";  // the lot's beds were levelled at 80 mm
  EXPECT_EQ(init_job(o).job_text, read_text_file(kLot / "job.toml"))
      << "rerun the command in data/examples/lab_lot/README.md";
}

// --fill levelled: no test is filled by mass (each fills the cylinder and is cut at the fill
// height), the weighed masses give each bed's bulk density, and the specimens share one bed per seed.
TEST(JobInit, ALevelledLotFillsToTheFillHeight) {
  const fs::path dir = fresh_dir("graincal_job_init_levelled");
  JobInitOptions o = options_for(specimens(kLot), dir / "job.toml");
  o.fill = "levelled";
  const JobInit init = init_job(o);
  EXPECT_EQ(init.job_text.find("sample_mass_kg ="), std::string::npos);
  EXPECT_NE(init.job_text.find("weighed_mass_kg = \"264 g\"   # 'Fill mass (g)'"), std::string::npos);
  std::ofstream(dir / "job.toml") << init.job_text;
  const CalibrationJob job = load_job_file(dir / "job.toml");
  ASSERT_EQ(job.tests.size(), 3u);
  for (const auto& t : job.tests) {
    EXPECT_EQ(t.scenario.sample_mass_kg, 0) << t.name;
    EXPECT_DOUBLE_EQ(t.scenario.apparatus.fill_height_m, 0.08) << t.name;
  }
  // 264 g in a 100 mm cylinder levelled at 80 mm: 0.264 / (pi 0.05^2 0.08) = 420.17 kg/m3.
  EXPECT_NEAR(job.tests[0].measured_bulk_density_kg_m3, 420.17, 0.01);
  o.fill = "funnel";
  try {
    init_job(o);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "--fill: 'funnel' is not a fill method (mass or levelled)");
  }
}

TEST(JobInit, ABlankRunGoesIntoTheJobAndIsSubtracted) {
  const fs::path dir = fresh_dir("graincal_job_init_blank");
  // A linear frame of 0.25 mm/kN loaded to 1 kN, 200 samples, as the blank run.
  Curve blank;
  for (int k = 0; k <= 200; ++k) {
    blank.time_s.push_back(0.05 * k);
    blank.force_n.push_back(5.0 * k);
    blank.displacement_m.push_back(2.5e-7 * 5.0 * k);
  }
  write_instron_csv(dir / "blank.csv", blank, {{"Synthetic", "yes"}});
  JobInitOptions o = options_for(specimens(kLot), dir / "job.toml");
  o.blank_test = dir / "blank.csv";
  const JobInit init = init_job(o);
  EXPECT_NE(init.job_text.find("blank_test = \"blank.csv\""), std::string::npos);
  std::ofstream(dir / "job.toml") << init.job_text;
  const CalibrationJob job = load_job_file(dir / "job.toml");
  for (const auto& t : job.tests) {
    ASSERT_TRUE(t.frame.has_value()) << t.name;
    EXPECT_NEAR(t.frame->compliance_m_per_n, 2.5e-7, 1e-12) << t.name;  // noise-free: exact to rounding
  }
}
