// The files of `calib fit` beyond result.json: a tiny fit on the analytic stand-in engine,
// written out by write_calibration_outputs, and report.md on a result changed by hand.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "analysis/synthetic.hpp"
#include "analytic_engine.hpp"
#include "core/text_file.hpp"
#include "io/config.hpp"
#include "report/calibration_report.hpp"
#include "report/fit_report.hpp"
#include "report/material_card.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {

struct TinyFit {
  fs::path dir = fs::temp_directory_path() / "graincal-test-fit-report";
  CalibrationJob job;
  CalibrationResult result;
  TinyFit() {
    fs::remove_all(dir);
    job = load_job_file(std::string(GRAINCAL_TEST_DATA) + "/config/good_job.toml");
    job.run_dir = dir / "run";
    job.packing_seeds = {1};
    Scenario truth = job.tests[0].scenario;
    truth.material.particle.shear_modulus_pa = 11e6;
    truth.material.particle_particle.static_friction = 0.5;
    fakes::AnalyticEngine engine;
    job.tests[0].measured = laboratory_curve(*engine.run(truth, dir, {}), truth);
    job.free[0].start = 15e6;
    job.free[1].start = 0.4;
    job.optimizer.max_evaluations = 12;
    std::ostringstream sink;
    ProgressBoard board(sink, 1e9);
    Evaluator evaluator(engine, job.run_dir, 2, &board);
    result = calibrate(job, evaluator, board);
  }
};

const TinyFit& tiny_fit() {
  static const TinyFit fit;
  return fit;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(FitReport, WriteCalibrationOutputsWritesTheMaterialFilesAndTheReport) {
  const TinyFit& f = tiny_fit();
  ASSERT_FALSE(f.result.best.failed);
  const fs::path out = f.dir / "result";
  write_calibration_outputs(f.job, f.result, out);
  for (const char* name : {"result.json", kMaterialCardFile, kMaterialIncludeFile, kFitReportFile})
    EXPECT_TRUE(fs::exists(out / name)) << name;
  const MaterialSet m = load_material_file(out / kMaterialCardFile);
  EXPECT_EQ(m.particle.shear_modulus_pa, f.result.parameters[0].value);
  EXPECT_EQ(m.particle_particle.static_friction, f.result.parameters[1].value);
  const std::string md = read_text_file(out / kFitReportFile);
  EXPECT_EQ(md.rfind("# Calibration of config-test: ", 0), 0u) << md;
  const auto& g = f.result.parameters[0];
  EXPECT_TRUE(has(md, fmt::format("| shear_modulus_pa | {:.6g} | [{:.6g}, {:.6g}] | {} | no |\n", g.value, g.lower_95,
                                  g.upper_95, g.identifiable ? "yes" : "NOT PINNED: " + g.reason)))
      << md;
  // The plot is linked where gnuplot drew it, else the page says why it is missing.
  if (fs::exists(out / "fit_d100.png"))
    EXPECT_TRUE(has(md, "![d100: measured against the best fit](fit_d100.png)\n")) << md;
  else
    EXPECT_TRUE(has(md, "No plot (fit_d100.png is missing: gnuplot was not found or failed)")) << md;
  EXPECT_TRUE(has(md, fmt::format("[{0}]({0})", kMaterialCardFile)));
  EXPECT_TRUE(has(md, fmt::format("[{0}]({0})", kMaterialIncludeFile)));
  EXPECT_TRUE(has(md, fmt::format("{} evaluations ({} by the optimizer, {} for the uncertainty), {} simulations run, {} "
                                  "from the cache",
                                  f.result.history.size(), f.result.optimization.evaluations,
                                  f.result.history.size() - static_cast<std::size_t>(f.result.optimization.evaluations),
                                  f.result.simulations_run, f.result.cache_hits)))
      << md;
}

TEST(FitReport, SaysWhatIsNotPinnedWhatWarnsAndWhyTheEstimateIsNotTheLowestRun) {
  CalibrationResult r = tiny_fit().result;
  const CalibrationJob& job = tiny_fit().job;
  auto& mu = r.parameters[1];
  mu.identifiable = false;
  mu.reason = "the curve is flat | in it";
  mu.suggestion = "direct shear box test (or angle of repose)";
  r.parameters[0].identifiable = true;
  r.warnings = {"shear_modulus_pa ended at its upper bound 6e+07: widen it"};
  ASSERT_FALSE(r.checks.empty());
  ASSERT_FALSE(r.checks[0].empty());
  r.checks[0][0].warnings = {"time step 0.4 of the Rayleigh time"};
  // A polished fit whose first run scored lower than the regression's point.
  r.optimization.polished = true;
  ASSERT_GE(r.optimization.evaluations, 3);
  const auto& estimate = r.history[static_cast<std::size_t>(r.optimization.evaluations) - 1];
  r.history[0].failed = false;
  r.history[0].objective = 0.5 * estimate.objective;
  const std::string md = fit_report_markdown(job, r, tiny_fit().dir / "nowhere", "2026-12-03T10:20:30Z");
  EXPECT_EQ(md.rfind("# Calibration of config-test: 2026-12-03T10:20:30Z\n", 0), 0u);
  EXPECT_TRUE(has(md, fmt::format("| static_friction | {:.6g} | [{:.6g}, {:.6g}] | NOT PINNED: the curve is flat \\| in "
                                  "it; suggested test: direct shear box test (or angle of repose) | no |\n",
                                  mu.value, mu.lower_95, mu.upper_95)))
      << md;
  EXPECT_TRUE(has(md, "## Next test\n\n- static_friction: direct shear box test (or angle of repose) (the curve is "
                      "flat \\| in it)\n"))
      << md;
  EXPECT_TRUE(has(md, "## Warnings\n\n- shear_modulus_pa ended at its upper bound 6e+07: widen it\n"
                      "- run check (d100, replicate 0): time step 0.4 of the Rayleigh time\n"))
      << md;
  EXPECT_TRUE(has(md, fmt::format("evaluated as evaluation {} (objective {:.6g}", r.optimization.evaluations,
                                  estimate.objective)))
      << md;
  EXPECT_TRUE(has(md, fmt::format("The lowest single run is another one: evaluation 1 with objective {:.6g} (nrmse",
                                  r.history[0].objective)))
      << md;
  EXPECT_TRUE(has(md, "because the closing regression smooths the packing noise")) << md;
  EXPECT_TRUE(has(md, "No plot (fit_d100.png is missing: gnuplot was not found or failed)")) << md;

  // All pinned, no warnings, and the regression's point the lowest run.
  for (auto& p : r.parameters) p.identifiable = true;
  r.warnings.clear();
  r.checks[0][0].warnings.clear();
  r.history[0].objective = 1e9;
  r.history[static_cast<std::size_t>(r.optimization.evaluations) - 1].objective = 0;
  const std::string clean = fit_report_markdown(job, r, tiny_fit().dir / "nowhere", "2026-12-03T10:20:30Z");
  EXPECT_TRUE(has(clean, "## Next test\n\nNone needed: these tests pin every parameter.\n")) << clean;
  EXPECT_TRUE(has(clean, "## Warnings\n\nNone.\n")) << clean;
  EXPECT_TRUE(has(clean, "It is also the lowest single run of the fit.\n")) << clean;
  EXPECT_FALSE(has(clean, "The lowest single run is another one")) << clean;
}
