// calib crosscheck [scenario.toml]: LIGGGHTS against the native kernel. Runs the golden
// impact suite on both engines (each against the analytic values and against the other),
// the same-packing oedometer comparison and the independent-fill comparison, prints one
// table of differences with their tolerances, writes an overlay PNG of the force-displacement
// curves, and exits with 1 when any difference exceeds its tolerance.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "commands.hpp"
#include "core/curve.hpp"
#include "core/error.hpp"
#include "analysis/objective.hpp"
#include "io/config.hpp"
#include "liggghts/impact_deck.hpp"
#include "native/impact.hpp"
#include "report/plot.hpp"
#include "verify/impact_golden.hpp"
#include "verify/oedometer_crosscheck.hpp"

namespace graincal::cli {
namespace fs = std::filesystem;
namespace {

struct Row {
  std::string check, quantity;
  double value = 0, tolerance = 0;
  bool pass = false;
};

void impact_rows(const fs::path& work, std::vector<Row>& rows) {
  for (const std::string& name : verify::golden_impact_cases()) {
    const verify::GoldenCase gc = verify::load_golden_case(verify::golden_impact_dir() / (name + ".toml"));
    const auto nat = verify::measure_impact(gc.input, native::simulate_impact(gc.input));
    for (const auto& c : verify::check_golden(gc, nat))
      rows.push_back({name + " native vs " + c.kind, c.quantity, c.kind == "expected" ? c.rel_error : c.measured,
                      c.kind == "expected" ? c.tolerance : c.reference, c.pass});
    const auto ligg_result = liggghts::run_impact(gc.input, work / "impact" / name);
    if (!ligg_result) {
      rows.push_back({name + " liggghts run", ligg_result.error().message, 1, 0, false});
      continue;
    }
    const auto ligg = verify::measure_impact(gc.input, *ligg_result);
    for (const auto& c : verify::check_golden(gc, ligg))
      rows.push_back({name + " liggghts vs " + c.kind, c.quantity, c.kind == "expected" ? c.rel_error : c.measured,
                      c.kind == "expected" ? c.tolerance : c.reference, c.pass});
    for (const auto& d : verify::compare_engines(gc, ligg, nat))
      rows.push_back({name + " liggghts vs native", d.quantity, d.rel_difference, verify::kEngineAgreement, d.pass});
  }
}

void plot_overlay(const Scenario& s, const std::vector<std::pair<std::string, const SimulationResult*>>& curves,
                  const fs::path& png) {
  PlotSpec spec{"LIGGGHTS vs native: force-displacement", png, {}};
  int k = 0;
  for (const auto& [title, result] : curves) {
    const fs::path csv = png.parent_path() / fmt::format("curve_{}.csv", k++);
    write_branches_csv(csv, split_branches(simulated_curve(*result, s.compliance_m_per_n), s.protocol.preload_force_n));
    spec.series.push_back({csv, title, title.find("native") != std::string::npos ? "lines lw 2 dt 2" : "lines lw 2"});
  }
  if (!plot_force_displacement(spec)) std::cerr << "warning: gnuplot failed; the CSVs are in " << png.parent_path() << "\n";
}

}  // namespace

void register_crosscheck(CLI::App& app) {
  struct Options {
    std::string scenario_file = std::string(GRAINCAL_SOURCE_DIR) + "/tests/data/ci_scale/scenario.toml";
    std::string work = "runs/crosscheck";
    unsigned seeds = 3;
    bool skip_impact = false, skip_oedometer = false, skip_independent = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("crosscheck", "compare LIGGGHTS and the native kernel (impacts and oedometer)");
  cmd->add_option("scenario", o->scenario_file, "oedometer scenario (TOML); default: the CI-scale scenario")
      ->check(CLI::ExistingFile);
  cmd->add_option("--work", o->work, "run folder (LIGGGHTS fills are cached under it)");
  cmd->add_option("--seeds", o->seeds, "packing seeds per engine for the independent-fill comparison")
      ->check(CLI::Range(2u, 20u));
  cmd->add_flag("--skip-impact", o->skip_impact, "skip the golden impact suite");
  cmd->add_flag("--skip-oedometer", o->skip_oedometer, "skip both oedometer comparisons");
  cmd->add_flag("--skip-independent", o->skip_independent, "skip the independent-fill comparison");
  cmd->callback([o] {
    run_command([&] {
      const fs::path work = fs::absolute(o->work);
      fs::create_directories(work);
      std::vector<Row> rows;
      if (!o->skip_impact) impact_rows(work, rows);
      if (!o->skip_oedometer) {
        const Scenario s = load_scenario_file(o->scenario_file);
        const liggghts::LiggghtsOptions lo{"liggghts", 1, work / "packings", {}, nullptr};
        auto same = verify::compare_same_packing(s, lo, work / "same_packing");
        if (!same) {
          rows.push_back({"oedometer same packing", same.error().message, 1, 0, false});
        } else {
          rows.push_back({"oedometer same packing", "NRMSE native vs liggghts", same->nrmse, verify::kSamePackingNrmse,
                          same->nrmse <= verify::kSamePackingNrmse});
          plot_overlay(s, {{"LIGGGHTS (same packing)", &same->liggghts}, {"native (same packing)", &same->native}},
                       work / "crosscheck_same_packing.png");
          std::cout << fmt::format("same packing: {} grains, NRMSE {:.4f}; plot {}\n", same->liggghts.particle_count,
                                   same->nrmse, (work / "crosscheck_same_packing.png").string());
        }
        if (!o->skip_independent) {
          std::vector<std::uint32_t> seeds;
          for (unsigned k = 1; k <= o->seeds; ++k) seeds.push_back(k);
          auto ind = verify::compare_independent_fills(s, lo, seeds, work / "independent");
          if (!ind) {
            rows.push_back({"oedometer independent fills", ind.error().message, 1, 0, false});
          } else {
            rows.push_back({"oedometer independent fills", "NRMSE of mean curves (band)", ind->mean_difference_nrmse,
                            ind->band_nrmse, ind->within_band()});
            std::cout << fmt::format("independent fills ({} seeds): mean-curve NRMSE {:.4f}, seed scatter liggghts "
                                     "{:.4f} native {:.4f}, band {:.4f}\n",
                                     seeds.size(), ind->mean_difference_nrmse, ind->liggghts_scatter_nrmse,
                                     ind->native_scatter_nrmse, ind->band_nrmse);
            std::vector<std::pair<std::string, const SimulationResult*>> curves;
            for (std::size_t k = 0; k < seeds.size(); ++k) {
              curves.push_back({fmt::format("LIGGGHTS seed {}", seeds[k]), &ind->liggghts[k]});
              curves.push_back({fmt::format("native seed {}", seeds[k]), &ind->native[k]});
            }
            fs::create_directories(work / "independent");
            plot_overlay(s, curves, work / "independent" / "crosscheck_independent.png");
          }
        }
      }
      int failed = 0;
      std::cout << fmt::format("{:<52} {:<28} {:>11} {:>11}  {}\n", "check", "quantity", "value", "tolerance", "");
      for (const Row& r : rows) {
        std::cout << fmt::format("{:<52} {:<28} {:>11.3e} {:>11.3e}  {}\n", r.check, r.quantity, r.value, r.tolerance,
                                 r.pass ? "ok" : "FAIL");
        failed += r.pass ? 0 : 1;
      }
      std::cout << fmt::format("{} of {} checks failed (value: relative error or difference; bounds: measured "
                               "value and bound)\n",
                               failed, rows.size());
      set_exit_code(failed ? 1 : 0);
    }, 2);
  });
}

}  // namespace graincal::cli
