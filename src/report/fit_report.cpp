// report.md: the fit on one page.
#include "report/fit_report.hpp"

#include <fmt/format.h>

#include "core/version.hpp"
#include "report/calibration_report.hpp"
#include "report/material_card.hpp"

namespace graincal {
namespace fs = std::filesystem;
namespace {

// Text for a markdown table cell: one line, pipes escaped.
std::string cell(const std::string& text) {
  std::string out;
  for (const char ch : text) {
    if (ch == '|') out += "\\|";
    else out += static_cast<unsigned char>(ch) < 0x20 ? ' ' : ch;
  }
  return out;
}

std::string values_of(const CalibrationResult& r, const Evaluation& e) {
  std::string out;
  for (std::size_t k = 0; k < e.physical.size() && k < r.parameters.size(); ++k)
    out += fmt::format("{}{} = {:.6g}", out.empty() ? "" : ", ", r.parameters[k].name, e.physical[k]);
  return out;
}

// The optimizer's evaluation with the lowest objective (failed ones left out); -1 if none.
int best_single_run(const CalibrationResult& r) {
  int best = -1;
  const int n = std::min<int>(r.optimization.evaluations, static_cast<int>(r.history.size()));
  for (int k = 0; k < n; ++k)
    if (!r.history[k].failed && (best < 0 || r.history[k].objective < r.history[best].objective)) best = k;
  return best;
}

std::string estimate_section(const CalibrationResult& r) {
  const int single = best_single_run(r);
  // A polished fit's estimate is its last optimizer evaluation (calibrate()).
  const int estimate = r.optimization.polished ? r.optimization.evaluations - 1 : single;
  if (estimate < 0 || estimate >= static_cast<int>(r.history.size()))
    return "No evaluation succeeded: there is no estimate.\n";
  std::string out;
  if (!r.optimization.polished)
    return fmt::format("The estimate is the best single evaluated run, evaluation {} (objective {:.6g}).\n", estimate + 1,
                       r.history[estimate].objective);
  out += fmt::format(
      "The estimate comes from the closing regression step: a Gauss-Newton step on a linear model of the residuals "
      "fitted to the nearby runs, evaluated as evaluation {} (objective {:.6g}, nrmse {:.4g}).\n",
      estimate + 1, r.history[estimate].objective, r.history[estimate].nrmse);
  if (single == estimate || single < 0) return out + "It is also the lowest single run of the fit.\n";
  out += fmt::format(
      "\nThe lowest single run is another one: evaluation {} with objective {:.6g} (nrmse {:.4g}) at {}. They differ "
      "because the closing regression smooths the packing noise that each single run carries: its point need not be "
      "the lowest single run, whose low objective owes part to the luck of its packing noise. The estimate is the "
      "regression's point; the material files carry it.\n",
      single + 1, r.history[single].objective, r.history[single].nrmse, values_of(r, r.history[single]));
  return out;
}

}  // namespace

std::string fit_report_markdown(const CalibrationJob& job, const CalibrationResult& r, const fs::path& out_dir,
                                const std::string& utc_time, bool material_files) {
  std::string md = fmt::format("# Calibration of {}: {}\n\n", job.name, utc_time);
  md += fmt::format("Job `{}`, engine {}, graincal {} ({}). The numbers in full: [result.json](result.json).\n\n",
                    provenance_path(job.source_path), job.engine, graincal_version(), graincal_git_commit());

  md += "## Fit per test\n\n";
  for (const auto& test : job.tests) {
    const std::string png = fmt::format("fit_{}.png", test_file_stem(test.name));
    md += fmt::format("### {}\n\nMeasurement `{}`{}.\n\n", test.name, provenance_path(test.measurement_path),
                      test.measured_is_synthetic ? " (synthetic)" : "");
    if (test.frame)
      md += fmt::format("The frame's travel from the blank test `{}` is subtracted from this curve: compliance {:.4g} mm/kN{}.\n\n",
                        provenance_path(test.blank_test_path), test.frame->compliance_m_per_n * 1e6,
                        test.frame->with_toe ? fmt::format(" with a seating toe of {:.3g} mm (spent by about {:.3g} N)",
                                                            test.frame->toe_m * 1e3, 3 * test.frame->toe_force_n)
                                             : "");
    if (fs::exists(out_dir / png))
      md += fmt::format("![{}: measured against the best fit]({})\n\n", test.name, png);
    else if (r.best.failed)
      md += fmt::format("No plot ({} is missing): every run at the estimate failed.\n\n", png);
    else
      md += fmt::format("No plot ({} is missing: gnuplot was not found or failed); the curves are in "
                        "curves_{}.csv.\n\n",
                        png, test_file_stem(test.name));
  }

  md += "## Parameters\n\n";
  md += "| parameter | value | 95 % interval | pinned | at bound |\n|---|---|---|---|---|\n";
  for (const auto& p : r.parameters) {
    std::string pinned = "yes";
    if (!p.identifiable) {
      pinned = "NOT PINNED: " + p.reason;
      if (!p.suggestion.empty()) pinned += "; suggested test: " + p.suggestion;
    }
    md += fmt::format("| {} | {:.6g} | [{:.6g}, {:.6g}] | {} | {} |\n", cell(p.name), p.value, p.lower_95, p.upper_95,
                      cell(pinned), p.at_bound ? "yes" : "no");
  }
  if (!r.best.failed)
    md += fmt::format("\nObjective {:.6g}, nrmse {:.4g}, seed scatter nrmse {:.4g}.\n", r.best.objective, r.best.nrmse,
                      r.best.detail.seed_scatter_nrmse);
  md += "\n## Estimate and best single run\n\n" + estimate_section(r);

  md += "\n## Warnings\n\n";
  std::string warnings;
  for (const auto& w : r.warnings) warnings += "- " + cell(w) + "\n";
  for (std::size_t t = 0; t < r.checks.size() && t < job.tests.size(); ++t)
    for (std::size_t s = 0; s < r.checks[t].size(); ++s)
      for (const auto& w : r.checks[t][s].warnings)
        warnings += fmt::format("- run check ({}, replicate {}): {}\n", job.tests[t].name, s, cell(w));
  md += warnings.empty() ? "None.\n" : warnings;

  md += "\n## Next test\n\n";
  std::string next;
  for (const auto& p : r.parameters)
    if (!p.identifiable)
      next += fmt::format("- {}: {} ({})\n", p.name, p.suggestion.empty() ? "no test is known to pin it" : p.suggestion,
                          cell(p.reason));
  md += next.empty() ? "None needed: these tests pin every parameter.\n" : next;

  const int evaluations = static_cast<int>(r.history.size());
  md += fmt::format(
      "\n## Cost\n\n{} evaluations ({} by the optimizer, {} for the uncertainty), {} simulations run, {} from the "
      "cache, {:.1f} s wall time; optimizer stop: {}.\n",
      evaluations, r.optimization.evaluations, evaluations - r.optimization.evaluations, r.simulations_run, r.cache_hits,
      r.wall_time_s, r.optimization.stop_reason);

  md += "\n## Calibrated material\n\n";
  if (material_files)
    md += fmt::format(
        "- [{0}]({0}): the job's material with the fitted values, for `material = ` in a scenario or job.\n"
        "- [{1}]({1}): its LIGGGHTS `fix property/global` lines, for `include` in a deck (the comments at its top say "
        "which pair style and walls they go with).\n",
        kMaterialCardFile, kMaterialIncludeFile);
  else
    md += "Not written: every run at the estimate failed.\n";
  return md;
}

}  // namespace graincal
