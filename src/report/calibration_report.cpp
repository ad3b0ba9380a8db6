// Result JSON, curve CSVs and the measured-vs-simulated plot of a calibration.
#include <ctime>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/hash.hpp"
#include "core/text_file.hpp"
#include "core/version.hpp"
#include "core/scenario_json.hpp"
#include "report/calibration_report.hpp"
#include "report/fit_report.hpp"
#include "report/material_card.hpp"
#include "report/plot.hpp"

namespace graincal {
namespace fs = std::filesystem;

std::string test_file_stem(const std::string& name) { return file_safe_name(name); }

nlohmann::json to_json(const CalibrationJob& job, const CalibrationResult& r) {
  nlohmann::json params = nlohmann::json::array();
  std::vector<std::string> not_pinned;
  for (const auto& p : r.parameters) {
    params.push_back({{"name", p.name},
                      {"value", p.value},
                      {"ci95", {p.lower_95, p.upper_95}},
                      {"standard_error_unit_box", std::isfinite(p.standard_error_unit) ? nlohmann::json(p.standard_error_unit)
                                                                                          : nlohmann::json("inf")},
                      {"identifiable", p.identifiable},
                      {"reason", p.reason},
                      {"suggested_test", p.suggestion},
                      {"at_bound", p.at_bound}});
    if (!p.identifiable) not_pinned.push_back(p.name);
  }
  nlohmann::json history = nlohmann::json::array();
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    const auto& e = r.history[k];
    history.push_back({{"index", k + 1}, {"parameters", e.physical}, {"objective", e.objective}, {"nrmse", e.nrmse},
                       {"failed", e.failed}, {"failures", e.failures}, {"simulations", e.simulation_keys},
                       {"role", static_cast<int>(k) < r.optimization.evaluations ? "optimizer" : "jacobian"}});
  }
  nlohmann::json scatter = nlohmann::json::array();
  for (const auto& t : r.best.detail.tests) {
    double load = 0, unload = 0;
    for (double v : t.loading.scatter_m) load = std::max(load, v);
    for (double v : t.unloading.scatter_m) unload = std::max(unload, v);
    scatter.push_back({{"test", t.test}, {"replicates", t.replicates}, {"max_loading_scatter_m", load},
                       {"max_unloading_scatter_m", unload}, {"scale_m", t.scale_m},
                       {"max_loading_scatter_relative", load / t.scale_m}});
  }
  nlohmann::json checks = nlohmann::json::array();
  for (std::size_t t = 0; t < r.checks.size(); ++t)
    for (std::size_t s = 0; s < r.checks[t].size(); ++s) {
      auto c = to_json(r.checks[t][s]);
      c["test"] = job.tests[t].name;
      c["replicate"] = s;
      checks.push_back(c);
    }
  nlohmann::json measurements = nlohmann::json::array();
  for (const auto& t : job.tests) {
    measurements.push_back({{"test", t.name}, {"file", t.measurement_path.string()}, {"synthetic", t.measured_is_synthetic},
                            {"sha_fnv1a64", hash_hex(read_text_file(t.measurement_path))}});
    if (t.frame)
      measurements.back()["frame_subtracted"] = {{"blank_test", t.blank_test_path.string()},
                                                 {"compliance_m_per_n", t.frame->compliance_m_per_n},
                                                 {"seating_toe_m", t.frame->toe_m},
                                                 {"seating_toe_force_n", t.frame->toe_force_n},
                                                 {"rms_residual_m", t.frame->rms_residual_m}};
  }
  std::string engine_version = r.best.replicates.empty() || r.best.replicates.front().empty()
                                   ? "unknown"
                                   : r.best.replicates.front().front().engine_version;
  return {{"job", job.name},
          {"parameters", params},
          {"not_pinned", not_pinned},
          {"warnings", r.warnings},
          {"objective", {{"value", r.best.objective}, {"nrmse", r.best.nrmse},
                         {"seed_scatter_nrmse", r.best.failed ? 0.0 : r.best.detail.seed_scatter_nrmse}}},
          {"optimizer", {{"algorithm", job.optimizer.algorithm}, {"evaluations", r.optimization.evaluations},
                         {"stop_reason", r.optimization.stop_reason}}},
          {"replicates", {{"packing_seeds", job.packing_seeds}, {"per_parameter_set", job.packing_seeds.size() * job.tests.size()}}},
          {"seed_scatter", scatter},
          {"identifiability", r.identifiability},
          {"checks", checks},
          {"history", history},
          {"simulations_run", r.simulations_run},
          {"cache_hits", r.cache_hits},
          {"wall_time_s", r.wall_time_s},
          {"provenance",
           {{"graincal_version", graincal_version()},
            {"graincal_git_commit", graincal_git_commit()},
            {"engine", job.engine},
            {"engine_version", engine_version},
            {"job_file", job.source_path.string()},
            {"job_file_fnv1a64", hash_hex(read_text_file(job.source_path))},
            {"measurements", measurements},
            {"best_simulation_keys", r.best.simulation_keys},
            {"finished_unix_time", static_cast<long>(std::time(nullptr))}}}};
}

void write_calibration_outputs(const CalibrationJob& job, const CalibrationResult& r, const fs::path& out_dir) {
  fs::create_directories(out_dir);
  std::ofstream(out_dir / "result.json") << to_json(job, r).dump(2) << "\n";
  for (std::size_t t = 0; t < job.tests.size() && !r.best.failed; ++t) {
    const auto& test = job.tests[t];
    const auto& cmp = r.best.detail.tests[t];
    const std::string base = test_file_stem(test.name);
    // Grid comparison (what the objective saw).
    std::ofstream grid(out_dir / fmt::format("curves_{}.csv", base));
    grid << "branch,force_n,measured_displacement_m,simulated_mean_displacement_m,seed_scatter_m\n";
    const auto write_branch = [&](const char* name, const BranchComparison& b) {
      for (std::size_t g = 0; g < b.force_n.size(); ++g)
        grid << fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g}\n", name, b.force_n[g], b.measured_m[g], b.mean_m[g], b.scatter_m[g]);
    };
    write_branch("loading", cmp.loading);
    write_branch("unloading", cmp.unloading);
    // Full curves, zeroed at the preload, for the plot.
    PlotSpec plot;
    plot.title = fmt::format("{}: measured vs best fit ({})", test.name, job.name);
    plot.png_path = out_dir / fmt::format("fit_{}.png", base);
    const Branches measured = split_branches(test.measured, test.scenario.protocol.preload_force_n);
    const fs::path measured_csv = out_dir / fmt::format("measured_{}.csv", base);
    write_branches_csv(measured_csv, measured);
    plot.series.push_back({measured_csv, "measured", "points pt 7 ps 0.3 lc rgb '#555555'"});
    for (std::size_t s = 0; s < r.best.replicates[t].size(); ++s) {
      const Branches sim = split_branches(simulated_curve(r.best.replicates[t][s], test.scenario.compliance_m_per_n),
                                          test.scenario.protocol.preload_force_n);
      const fs::path sim_csv = out_dir / fmt::format("simulated_{}_replicate{}.csv", base, s);
      write_branches_csv(sim_csv, sim);
      plot.series.push_back({sim_csv, fmt::format("simulated, replicate {}", s), "lines lw 2"});
    }
    plot_force_displacement(plot);
  }
  const std::string now = utc_time_now();
  // A fit whose every run at the estimate failed has no material to hand on.
  const bool material = !r.best.failed;
  if (material) {
    write_text_file(out_dir / kMaterialCardFile, material_card_toml(job, r, now));
    write_text_file(out_dir / kMaterialIncludeFile, material_card_liggghts(job, r, now));
  }
  write_text_file(out_dir / kFitReportFile, fit_report_markdown(job, r, out_dir, now, material));
}

}  // namespace graincal
