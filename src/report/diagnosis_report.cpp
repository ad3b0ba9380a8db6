#include "report/diagnosis_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/text_file.hpp"

namespace graincal::diagnosis {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// JSON has no NaN or infinity: they become null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json feature_json(const FeatureStats& f) {
  return {{"test", f.test},           {"feature", f.feature},   {"is_curve", f.is_curve},
          {"n", f.n},                 {"mean", number(f.mean)}, {"rms", number(f.rms)},
          {"band_rms", number(f.band_rms)}, {"z_mean", number(f.z_mean)}, {"z_rms", number(f.z_rms)},
          {"band_p", number(f.band_p)}, {"durbin_watson", number(f.durbin_watson)}, {"runs", f.runs},
          {"runs_p", number(f.runs_p)}, {"beyond_band", f.beyond_band}, {"structured", f.structured}};
}

nlohmann::json where_json(const WhereAnalysis& w) {
  nlohmann::json j{{"curve_rms", number(w.curve_rms)}, {"observable_rms", number(w.observable_rms)},
                   {"objective", number(w.objective)}, {"noise_floor", number(w.noise_floor)},
                   {"band_level", number(w.band_level)}, {"runs_level", number(w.runs_level)},
                   {"structured_gap", w.structured_gap}};
  for (const auto* part : {"per_test", "pooled", "by_test"}) j[part] = nlohmann::json::array();
  for (const auto& f : w.per_test) j["per_test"].push_back(feature_json(f));
  for (const auto& f : w.pooled) j["pooled"].push_back(feature_json(f));
  for (const auto& f : w.by_test) j["by_test"].push_back(feature_json(f));
  return j;
}

std::string describe_values(const ParamValues& v) {
  std::string out;
  for (const auto& [name, value] : v) out += fmt::format("{}{} = {:.4g}", out.empty() ? "" : ", ", name, value);
  return out;
}

nlohmann::json values_json(const ParamValues& v) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [name, value] : v) j[name] = number(value);
  return j;
}

std::string percent(double fraction) { return std::isfinite(fraction) ? fmt::format("{:.0f} %", 100 * fraction) : "-"; }
std::string fixed1(double v) { return std::isfinite(v) ? fmt::format("{:.1f}", v) : "inf"; }

std::string feature_table(const WhereAnalysis& before, const WhereAnalysis* after) {
  std::string out = after ? "| feature | n | mean before | rms before | z_rms before | runs p (min) | DW (min) | flagged | rms after | z_rms after |\n"
                            "|---|---|---|---|---|---|---|---|---|---|\n"
                          : "| feature | n | mean | rms | z_rms | band p | runs p | flagged |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& f : before.pooled) {
    const FeatureStats* a = after ? after->pooled_feature(f.feature) : nullptr;
    const std::string flag = f.beyond_band ? (f.structured ? "band, runs" : "band") : (f.structured ? "runs" : "");
    if (after) {
      out += fmt::format("| {} | {} | {:+.2f} % | {:.2f} % | {:.1f} | {} | {} | {} | {} | {} |\n", f.feature, f.n,
                         100 * f.mean, 100 * f.rms, f.z_rms, f.is_curve ? fmt::format("{:.2g}", f.runs_p) : "-",
                         std::isfinite(f.durbin_watson) ? fmt::format("{:.2f}", f.durbin_watson) : "-", flag,
                         a ? fmt::format("{:.2f} %", 100 * a->rms) : "-", a ? fmt::format("{:.1f}", a->z_rms) : "-");
    } else {
      out += fmt::format("| {} | {} | {:+.2f} % | {:.2f} % | {:.1f} | {:.2g} | {} | {} |\n", f.feature, f.n, 100 * f.mean,
                         100 * f.rms, f.z_rms, f.band_p, f.is_curve ? fmt::format("{:.2g}", f.runs_p) : "-", flag);
    }
  }
  return out;
}

void write_csvs(const DiagnosisResult& d, const ReportFiles& files) {
  const Candidate* best = d.best_candidate();
  std::string residuals = "test,branch,feature,force_n,residual_before,residual_after,band\n";
  const auto& r0 = d.baseline.residuals;
  for (std::size_t i = 0; i < r0.size(); ++i) {
    if (!r0[i].is_curve) continue;
    const double after = best ? best->fit.residuals[i].value : kNaN;
    residuals += fmt::format("{},{},{},{:.6g},{:.6g},{:.6g},{:.6g}\n", r0[i].test_name,
                             r0[i].unloading ? "unloading" : "loading", r0[i].feature, r0[i].force_n, r0[i].value,
                             after, r0[i].band);
  }
  write_text_file(files.residuals_csv, residuals);
  std::string features = "feature,z_rms_before,z_rms_after,rms_before,rms_after\n";
  for (const auto& f : d.before.pooled) {
    const FeatureStats* a = best ? d.after.pooled_feature(f.feature) : nullptr;
    features += fmt::format("{},{:.6g},{:.6g},{:.6g},{:.6g}\n", f.feature, f.z_rms, a ? a->z_rms : kNaN, f.rms,
                            a ? a->rms : kNaN);
  }
  write_text_file(files.features_csv, features);
}

// gnuplot scripts read the CSVs; the PNGs are drawn from them, never from memory.
bool draw_plots(const ReportFiles& files, const std::filesystem::path& dir, const ReportSettings& settings,
                const std::string& best_label, std::string& message) {
  const std::string features_script = fmt::format(
      "set terminal pngcairo size 1100,600 noenhanced\n"
      "set output '{}'\n"
      "set datafile separator ','\n"
      "set title 'Residual by segment and observable, relative to the packing-noise band'\n"
      "set ylabel 'rms(residual / band)'\n"
      "set logscale y\nset yrange [0.1:*]\nset xtics rotate by -35\nset grid ytics\n"
      "set style fill solid 0.7\nset boxwidth 0.38\n"
      "plot '{}' using ($0-0.2):2:xtic(1) skip 1 with boxes title 'baseline', \\\n"
      "     '' using ($0+0.2):3 skip 1 with boxes title 'with {}', \\\n"
      "     1 with lines dashtype 2 lc rgb 'black' title 'packing noise (1 band)'\n",
      files.features_png.string(), files.features_csv.string(), best_label);
  const std::string residuals_script = fmt::format(
      "set terminal pngcairo size 1100,800 noenhanced\n"
      "set output '{0}'\n"
      "set datafile separator ','\n"
      "set multiplot layout 2,1 title 'Residual (sim - meas) / peak measured displacement'\n"
      "set grid\nset ylabel 'residual [%]'\n"
      "do for [b in 'loading unloading'] {{\n"
      "  set title b.' branch'\n  set xlabel 'force [N]'\n"
      "  plot '{1}' using 4:(strcol(2) eq b ? 100*$7 : NaN) skip 1 with points pt 1 ps 0.3 lc rgb 'gray' title '+1 band', \\\n"
      "       '' using 4:(strcol(2) eq b ? -100*$7 : NaN) skip 1 with points pt 1 ps 0.3 lc rgb 'gray' title '-1 band', \\\n"
      "       '' using 4:(strcol(2) eq b ? 100*$5 : NaN) skip 1 with points pt 7 ps 0.6 title 'baseline', \\\n"
      "       '' using 4:(strcol(2) eq b ? 100*$6 : NaN) skip 1 with points pt 5 ps 0.6 title 'with {2}'\n"
      "}}\nunset multiplot\n",
      files.residuals_png.string(), files.residuals_csv.string(), best_label);
  write_text_file(dir / "features.gp", features_script);
  write_text_file(dir / "residuals.gp", residuals_script);
  if (settings.gnuplot.empty()) {
    message = "no gnuplot configured; the scripts features.gp and residuals.gp are written";
    return false;
  }
  for (const char* script : {"features.gp", "residuals.gp"}) {
    const std::string command = fmt::format("'{}' '{}' > '{}' 2>&1", settings.gnuplot, (dir / script).string(),
                                            (dir / "gnuplot.log").string());
    if (const int rc = std::system(command.c_str()); rc != 0) {
      message = fmt::format("gnuplot failed on {} (status {}), see gnuplot.log", script, rc);
      return false;
    }
  }
  return true;
}

}  // namespace

nlohmann::json to_json(const DiagnosisResult& d) {
  nlohmann::json j{{"model", d.model_name},
                   {"verdict", d.verdict},
                   {"where", d.where_text},
                   {"null_verdict", d.null_verdict()},
                   {"partial", d.partial},
                   {"baseline", {{"values", values_json(d.baseline.values)}, {"objective", number(d.baseline.objective)},
                                 {"aicc", number(d.baseline_aicc)}, {"bic", number(d.baseline_bic)},
                                 {"fit_objective", number(d.baseline_fit_objective)},
                                 {"projected_from", d.baseline_projected_from}}},
                   {"gap_before", number(d.gap_before)},
                   {"heldout_before", number(d.heldout_before)},
                   {"holdout", d.holdout_description},
                   {"information_criteria", {{"n", d.n}, {"rho1", number(d.rho1)}, {"n_eff", number(d.n_eff)}}},
                   {"before", where_json(d.before)},
                   {"candidates", nlohmann::json::array()}};
  for (std::size_t i = 0; i < d.candidates.size(); ++i) {
    const Candidate& c = d.candidates[i];
    nlohmann::json cj{{"label", c.label}, {"effects", c.effects}, {"fitted", c.fitted}};
    if (c.fitted) {
      cj.update({{"rank", i + 1}, {"k", c.k}, {"gap_after", number(c.gap_after)}, {"reduction", number(c.reduction)},
                 {"excess_reduction", number(c.excess_reduction)}, {"aicc", number(c.aicc)}, {"bic", number(c.bic)},
                 {"delta_aicc", number(c.delta_aicc)}, {"delta_bic", number(c.delta_bic)},
                 {"heldout_after", number(c.heldout_after)}, {"heldout_reduction", number(c.heldout_reduction)},
                 {"refills", c.refills}, {"beats_lottery", c.beats_lottery},
                 {"lottery_best", number(c.lottery_best)}, {"lottery_beds", c.lottery_beds},
                 {"lottery_p", number(c.lottery_p)},
                 {"supported", c.supported}, {"explains", c.explains}, {"feature_z_rms", c.feature_z_rms}, {"values", values_json(c.fit.values)}});
    } else {
      cj["skip_reason"] = c.skip_reason;
    }
    j["candidates"].push_back(cj);
  }
  if (d.decisive) {
    const DecisiveTest& t = *d.decisive;
    nlohmann::json predictions = nlohmann::json::array();
    for (const auto& p : t.predictions)
      predictions.push_back({{"test", p.test}, {"reading", p.reading}, {"unit", p.unit}, {"on_test", p.on_test},
                             {"not_available", p.not_available}, {"value_a", number(p.value_a)},
                             {"value_b", number(p.value_b)}, {"band", number(p.band)},
                             {"separation", number(p.separation)}});
    j["decisive_test"] = {{"a", t.a.label}, {"b", t.b.label}, {"text", t.text},
                          {"decides", t.best ? nlohmann::json(t.predictions[*t.best].test) : nlohmann::json(nullptr)},
                          {"predictions", predictions}};
  }
  if (const Candidate* best = d.best_candidate()) {
    j["best"] = best->label;
    j["after"] = where_json(d.after);
    j["extra_parameters"] = nlohmann::json::array();
    for (const auto& p : best->extra_parameters)
      j["extra_parameters"].push_back({{"name", p.name}, {"unit", p.unit}, {"value", number(p.value)}, {"sigma", number(p.sigma)}});
  }
  return j;
}

std::string decisive_markdown(const DiagnosisResult& d) {
  if (!d.decisive) return "";
  const DecisiveTest& t = *d.decisive;
  std::string md = fmt::format(
      "## Which test would decide\n\n{}.\n\nEach extra test as the model predicts it at both models' fitted "
      "parameters, against one specimen's noise band:\n\n| test | reads | {} | {} | band | bands apart |\n"
      "|---|---|---|---|---|---|\n",
      t.text, t.a.label, t.b.label);
  for (const auto& p : t.predictions) {
    if (!p.not_available.empty()) {
      md += fmt::format("| {} | {} | - | - | - | not predicted: {} |\n", p.test, p.reading.empty() ? "-" : p.reading,
                        p.not_available);
      continue;
    }
    const auto value = [&](double v) { return p.unit.empty() ? fmt::format("{:.4g}", v) : fmt::format("{:.4g} {}", v, p.unit); };
    md += fmt::format("| {} | {} | {} | {} | {} | {:.1f} |\n", p.test, p.reading, value(p.value_a), value(p.value_b),
                      value(p.band), p.separation);
  }
  return md + "\n";
}

std::string candidate_table_markdown(const DiagnosisResult& d) {
  std::string out =
      "| rank | candidate | k | gap reduction | excess-gap reduction | dAICc | dBIC | held-out reduction | supported | explains |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n";
  std::size_t rank = 0;
  for (const auto& c : d.candidates) {
    if (!c.fitted) continue;
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", ++rank, c.label, c.k, percent(c.reduction),
                       percent(c.excess_reduction), fixed1(c.delta_aicc), fixed1(c.delta_bic),
                       percent(c.heldout_reduction),
                       c.supported ? "yes" : c.beats_lottery ? "no" : "no: loses the packing lottery",
                       c.explains ? "yes" : "no");
  }
  for (const auto& c : d.candidates)
    if (!c.fitted) out += fmt::format("| - | {} | - | - | - | - | - | - | not fitted: {} | - |\n", c.label, c.skip_reason);
  return out;
}

std::string report_markdown(const DiagnosisResult& d, const ReportSettings& settings, const ReportFiles& files) {
  const Candidate* best = d.best_candidate();
  std::string md = fmt::format("# {}\n\nModel: {}\n\n## Verdict\n\n{}\n\n", settings.title, d.model_name, d.verdict);
  md += decisive_markdown(d);
  md += fmt::format(
      "## Where\n\nBaseline gap: RMS {:.3g} of the normalised residuals (curves: {:.2f} % of the peak displacement; "
      "observables: {:.2f} % relative). A feature is flagged when its chi-square against the seed-scatter band has "
      "p < {:.2g}, or its runs test p < {:.2g} (family alpha {:g}, Bonferroni-split).\n\n",
      d.gap_before, 100 * d.before.curve_rms, 100 * d.before.observable_rms, d.before.band_level, d.before.runs_level,
      d.segments.family_alpha);
  double band_dof = 0;
  for (const auto& f : d.before.per_test) band_dof = std::max(band_dof, f.band_dof);
  if (band_dof > 0)
    md += fmt::format(
        "The band was measured once, from replicate runs at the baseline start ({:.0f} degrees of freedom): "
        "each chi-square is then an F test against that estimate.\n\n",
        band_dof);
  double rho_sum = 0;
  std::size_t curve_points = 0;
  for (const auto& r : d.baseline.residuals)
    if (r.is_curve) {
      rho_sum += r.band_lag1_correlation;
      ++curve_points;
    }
  if (curve_points > 0 && rho_sum > 0)
    md += fmt::format(
        "The band's points correlate along a branch at lag-1 rho = {:.2f} (mean over the curve points): the "
        "runs tests count sign changes against that correlation, not against independent points.\n\n",
        rho_sum / static_cast<double>(curve_points));
  if (!d.baseline_projected_from.empty())
    md += fmt::format(
        "The baseline is the {} refit's baseline parameters with its effect dropped ({}), which scored {:.3g} "
        "against the baseline fit's {:.3g}: the gaps are measured from the better of the two.\n\n",
        d.baseline_projected_from, describe_values(d.baseline.values), d.baseline.objective, d.baseline_fit_objective);
  md += feature_table(d.before, best ? &d.after : nullptr);
  md += "\nPer test (all curve points):\n\n| test | rms | z_rms | runs p |\n|---|---|---|---|\n";
  for (const auto& t : d.before.by_test)
    md += fmt::format("| {} | {:.2f} % | {:.1f} | {:.2g} |\n", t.test, 100 * t.rms, t.z_rms, t.runs_p);
  if (files.plots_drawn)
    md += fmt::format("\n![residual by segment]({})\n\n![residuals along the force]({})\n",
                      files.features_png.filename().string(), files.residuals_png.filename().string());
  else
    md += "\nPlots not drawn: " + files.plot_message + "\n";
  if (d.candidates.empty()) return md;
  md += fmt::format(
      "\n## Which\n\nCandidates refitted from the baseline optimum, ranked by AICc on the effective sample size "
      "n_eff = {:.1f} (n = {:.0f}, lag-1 autocorrelation {:.2f}). Held-out: {}.\n\n",
      d.n_eff, d.n, d.rho1, d.holdout_description);
  for (const auto& c : d.candidates)
    if (c.lottery_beds > 0)
      md += fmt::format(
          "Packing lottery for {} (it refills the bed: a new packing with every value it tries): the baseline model at "
          "its baseline parameters, effect dropped, scored {:.3g} at best on {} other beds, against its {:.3g}; the "
          "chance that the best of {} new fills (its predictions) does as well is p = {:.2g}{}.\n\n",
          c.label, c.lottery_best, c.lottery_beds, c.fit.objective, c.fit.evaluations, c.lottery_p,
          c.beats_lottery ? "" : ": a new fill alone could have done it, so it is not supported");
  md += candidate_table_markdown(d);
  md += "\nGap per segment, rms(residual / band), baseline and each fitted candidate:\n\n| model |";
  for (const auto& name : segment::all()) md += fmt::format(" {} |", name);
  md += "\n|---|";
  for (std::size_t i = 0; i < segment::all().size(); ++i) md += "---|";
  md += "\n| baseline |";
  for (const auto& name : segment::all())
    md += d.before.pooled_feature(name) ? fmt::format(" {:.1f} |", d.before.pooled_feature(name)->z_rms) : " - |";
  for (const auto& c : d.candidates) {
    if (!c.fitted) continue;
    md += fmt::format("\n| {} |", c.label);
    for (const auto& name : segment::all()) {
      const auto it = c.feature_z_rms.find(name);
      md += it == c.feature_z_rms.end() ? " - |" : fmt::format(" {:.1f} |", it->second);
    }
  }
  md += "\n";
  if (!best) return md;
  md += fmt::format("\n## How far: {}\n\n| gap | baseline | with {} | reduction |\n|---|---|---|---|\n", best->label, best->label);
  md += fmt::format("| total (fitting data) | {:.3g} | {:.3g} | {} |\n", d.gap_before, best->gap_after, percent(best->reduction));
  md += fmt::format("| held-out | {:.3g} | {:.3g} | {} |\n", d.heldout_before, best->heldout_after,
                    percent(best->heldout_reduction));
  for (const auto& f : d.before.pooled)
    if (const FeatureStats* a = d.after.pooled_feature(f.feature))
      md += fmt::format("| {} | {:.2f} % | {:.2f} % | {} |\n", f.feature, 100 * f.rms, 100 * a->rms,
                        percent(f.rms > 0 ? 1 - a->rms / f.rms : 0));
  md += "\nFitted extra parameters (one standard deviation from the finite-difference Jacobian):\n\n";
  for (const auto& p : best->extra_parameters)
    md += fmt::format("- {} = {:.4g} +/- {:.2g}{}\n", p.name, p.value, p.sigma, p.unit == "1" ? "" : " " + p.unit);
  return md;
}

ReportFiles write_report(const DiagnosisResult& d, const std::filesystem::path& directory, const ReportSettings& settings) {
  std::filesystem::create_directories(directory);
  ReportFiles files;
  files.markdown = directory / "diagnosis.md";
  files.json = directory / "diagnosis.json";
  files.residuals_csv = directory / "residuals.csv";
  files.features_csv = directory / "features.csv";
  files.features_png = directory / "residual_by_segment.png";
  files.residuals_png = directory / "residuals_along_force.png";
  write_csvs(d, files);
  const Candidate* best = d.best_candidate();
  files.plots_drawn = draw_plots(files, directory, settings, best ? best->label : "no candidate", files.plot_message);
  write_text_file(files.json, to_json(d).dump(2));
  write_text_file(files.markdown, report_markdown(d, settings, files));
  return files;
}

std::string write_diagnose_job_outputs(const CalibrationJob& job, const DiagnoseJobResult& r, const RunCounts& counts,
                                       const std::filesystem::path& out_dir) {
  if (r.selfcheck) {
    const SelfCheckResult& sc = *r.selfcheck;
    std::string md = "# Diagnosis self-check (synthetic data)\n\n";
    md += fmt::format("Engine {}; baseline truth from {}. {}\n\n", job.engine, r.baseline_source, r.budget_text);
    md += "## Confusion table\n\n" + sc.confusion_table() + "\n## Cases\n\n" + sc.summary_table();
    md += fmt::format("\n{} of {} correct; {} simulations run, {} from cache; wall time {:.0f} s.\n", sc.correct(),
                      sc.cases.size(), counts.simulations_run, counts.cache_hits, counts.wall_time_s);
    std::filesystem::create_directories(out_dir);
    std::ofstream(out_dir / "selfcheck.md") << md;
    return md;
  }
  const DiagnosisResult& d = *r.diagnosis;
  const auto files = write_report(d, out_dir);
  const std::string budget_md = fmt::format(
      "\n## Evaluation budget\n\n{}\nBaseline from {}. {} predictions ({} failed), {} simulations run, {} from "
      "cache, wall time {:.0f} s.\n",
      r.budget_text, r.baseline_source, r.predictions, r.failed_predictions, counts.simulations_run, counts.cache_hits,
      counts.wall_time_s);
  std::string confirm_md;
  if (r.confirmation) {
    const Confirmation& c = *r.confirmation;
    confirm_md = fmt::format("\n## Confirmed on {}\n\n{}\n\n| fit | gap on {} | gap on {} | beyond noise | beyond noise | "
                             "closes | closes |\n|---|---|---|---|---|---|---|\n",
                             c.confirmed_on, c.summary, c.explored_on, c.confirmed_on);
    for (const ConfirmedFit& f : c.fits)
      confirm_md += fmt::format("| {} | {:.4g} | {:.4g} | {:.4g} | {:.4g} | {:.0f} % | {:.0f} % |\n", f.label, f.gap_explored,
                                f.gap_confirmed, f.excess_explored, f.excess_confirmed, 100 * f.reduction_explored,
                                100 * f.reduction_confirmed);
  }
  std::ofstream(files.markdown, std::ios::app) << budget_md << confirm_md;
  nlohmann::json j = to_json(d);
  if (r.confirmation) {
    nlohmann::json fits = nlohmann::json::array();
    for (const ConfirmedFit& f : r.confirmation->fits)
      fits.push_back({{"label", f.label}, {"effects", f.effects}, {"gap_explored", f.gap_explored},
                      {"gap_confirmed", f.gap_confirmed}, {"excess_explored", f.excess_explored},
                      {"excess_confirmed", f.excess_confirmed}, {"reduction_explored", f.reduction_explored},
                      {"reduction_confirmed", f.reduction_confirmed}});
    j["confirmation"] = {{"explored_on", r.confirmation->explored_on}, {"confirmed_on", r.confirmation->confirmed_on},
                         {"fits", fits}, {"not_confirmed", r.confirmation->not_confirmed},
                         {"agrees", r.confirmation->agrees}, {"predictions", r.confirmation->predictions}};
  }
  j["budget"] = {{"evaluations_per_fit", r.evaluations}, {"tests", job.tests.size()},
                 {"packing_seeds", job.packing_seeds}, {"predictions", r.predictions},
                 {"failed_predictions", r.failed_predictions}, {"simulations_run", counts.simulations_run},
                 {"cache_hits", counts.cache_hits}, {"wall_time_s", counts.wall_time_s},
                 {"baseline_source", r.baseline_source}};
  std::ofstream(files.json) << j.dump(2) << "\n";
  return d.verdict + "\n\n" + (d.decisive ? "Which test would decide: " + d.decisive->text + "\n\n" : "") +
         candidate_table_markdown(d) + budget_md + confirm_md +
         fmt::format("report in {}\n", files.markdown.string());
}

}  // namespace graincal::diagnosis
