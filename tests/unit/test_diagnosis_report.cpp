// The report carries what the diagnosis computed: the verdict, the ranked table, the
// numbers in JSON and CSV, and plots drawn from the CSVs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "report/diagnosis_report.hpp"
#include "diagnosis/selfcheck.hpp"
#include "diagnosis/effects/registry.hpp"
#include "support/fake_oedometer.hpp"

using namespace graincal;
using namespace graincal::diagnosis;
namespace fs = std::filesystem;

namespace {
std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("graincal_{}_{}", name, ::getpid());
  fs::remove_all(dir);
  return dir;
}

DiagnosisResult plasticity_diagnosis() {
  const FakeOedometer model(FakeOedometer::default_tests());
  ParamValues truth = FakeOedometer::reference_truth();
  truth["plasticity_ratio"] = find_effect("contact_plasticity").parameters.front().example;
  return diagnose(model, synthetic_measurement(model, truth, {"contact_plasticity"}, 21), model.nominal());
}
}  // namespace

TEST(DiagnosisReport, MarkdownJsonAndCsvCarryTheComputedVerdictAndRanking) {
  const DiagnosisResult d = plasticity_diagnosis();
  const Candidate* best = d.best_candidate();
  ASSERT_NE(best, nullptr) << d.verdict;
  ASSERT_EQ(best->label, "contact_plasticity");
  const fs::path dir = fresh_dir("report");
  const ReportFiles files = write_report(d, dir, ReportSettings{.gnuplot = "gnuplot"});
  const std::string md = slurp(files.markdown);

  // The verdict: computed numbers, in plain language.
  EXPECT_NE(d.verdict.find("contact_plasticity explains it"), std::string::npos) << d.verdict;
  EXPECT_NE(d.verdict.find(fmt::format("shrinks the total gap by {:.0f} %", 100 * best->reduction)), std::string::npos);
  EXPECT_NE(d.verdict.find(fmt::format("the held-out gap by {:.0f} %", 100 * best->heldout_reduction)), std::string::npos);
  EXPECT_NE(md.find(fmt::format("## Verdict\n\n{}\n", d.verdict)), std::string::npos);

  // The ranked table: fitted candidates in AICc order, each row with its own numbers.
  std::size_t last_position = 0, rank = 0;
  double last_aicc = -INFINITY;
  for (const auto& c : d.candidates) {
    if (!c.fitted) {
      EXPECT_NE(md.find(fmt::format("| - | {} |", c.label)), std::string::npos) << c.label;
      EXPECT_NE(md.find(c.skip_reason), std::string::npos);
      continue;
    }
    EXPECT_GE(c.aicc, last_aicc);
    last_aicc = c.aicc;
    const std::string row = fmt::format("| {} | {} | {} | {:.0f} % |", ++rank, c.label, c.k, 100 * c.reduction);
    const std::size_t at = md.find(row);
    ASSERT_NE(at, std::string::npos) << row;
    EXPECT_GT(at, last_position) << "rows out of rank order at " << c.label;
    last_position = at;
    const std::string line = md.substr(at, md.find('\n', at) - at);
    EXPECT_NE(line.find(fmt::format("| {:.1f} |", c.delta_aicc)), std::string::npos) << line;
  }
  EXPECT_GE(rank, 2u);
  EXPECT_NE(md.find(fmt::format("- plasticity_ratio = {:.4g} +/- {:.2g}", best->extra_parameters.front().value,
                                best->extra_parameters.front().sigma)),
            std::string::npos);

  // JSON holds the same numbers.
  const auto j = nlohmann::json::parse(slurp(files.json));
  EXPECT_EQ(j["verdict"], d.verdict);
  EXPECT_EQ(j["best"], "contact_plasticity");
  EXPECT_EQ(j["candidates"][0]["label"], d.candidates[0].label);
  EXPECT_DOUBLE_EQ(j["candidates"][0]["delta_aicc"].get<double>(), d.candidates[0].delta_aicc);
  EXPECT_EQ(j["extra_parameters"][0]["name"], "plasticity_ratio");
  EXPECT_DOUBLE_EQ(j["information_criteria"]["n_eff"].get<double>(), d.n_eff);

  // CSV: one row per curve residual, the baseline value of the first one.
  const std::string csv = slurp(files.residuals_csv);
  std::size_t curve_points = 0;
  for (const auto& r : d.baseline.residuals) curve_points += r.is_curve ? 1 : 0;
  EXPECT_EQ(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')), curve_points + 1);
  const auto& r0 = d.baseline.residuals.front();
  EXPECT_NE(csv.find(fmt::format("{},loading,{},{:.6g},{:.6g},", r0.test_name, r0.feature, r0.force_n, r0.value)),
            std::string::npos);

  // Plots: PNGs drawn by gnuplot from those CSVs and linked from the Markdown.
  if (!files.plots_drawn) GTEST_SKIP() << "gnuplot not usable here: " << files.plot_message;
  for (const auto& png : {files.features_png, files.residuals_png}) {
    const std::string bytes = slurp(png);
    ASSERT_GT(bytes.size(), 1000u) << png;
    EXPECT_EQ(bytes.substr(1, 3), "PNG") << png;
    EXPECT_NE(md.find(fmt::format("({})", png.filename().string())), std::string::npos);
  }
  fs::remove_all(dir);
}

TEST(DiagnosisReport, NullCaseReportsNoGapAndNoCandidates) {
  const FakeOedometer model(FakeOedometer::default_tests());
  const DiagnosisResult d =
      diagnose(model, synthetic_measurement(model, FakeOedometer::reference_truth(), {}, 22), model.nominal());
  ASSERT_TRUE(d.null_verdict());
  const fs::path dir = fresh_dir("null_report");
  const ReportFiles files = write_report(d, dir, ReportSettings{.gnuplot = ""});
  const std::string md = slurp(files.markdown);
  EXPECT_NE(md.find("no structured gap beyond packing noise"), std::string::npos);
  EXPECT_EQ(md.find("## Which"), std::string::npos);
  EXPECT_NE(md.find("Plots not drawn: no gnuplot configured"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "features.gp"));
  EXPECT_EQ(nlohmann::json::parse(slurp(files.json))["null_verdict"], true);
  // The fake's noise is independent from point to point: no correlation is claimed. A band
  // correlated along the branches (as a DEM probe measures it) is reported with its value.
  EXPECT_EQ(md.find("correlate along a branch"), std::string::npos);
  DiagnosisResult correlated = d;
  for (auto& r : correlated.baseline.residuals) r.band_lag1_correlation = r.is_curve ? 0.8 : 0.0;
  const std::string md_correlated = slurp(write_report(correlated, dir, ReportSettings{.gnuplot = ""}).markdown);
  EXPECT_NE(md_correlated.find("correlate along a branch at lag-1 rho = 0.80"), std::string::npos);
  fs::remove_all(dir);
}
