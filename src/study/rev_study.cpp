#include "study/rev_study.hpp"

#include <chrono>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "core/error.hpp"
#include "core/hash.hpp"
#include "core/text_file.hpp"
#include "liggghts/engine.hpp"
#include "native/chamber.hpp"
#include "study/kept_runs.hpp"

namespace graincal {
namespace {

namespace fs = std::filesystem;

// The quantities the REV is decided on, the brief's: porosity, E, k_x, k_y.
std::vector<RevQuantity> empty_quantities(std::size_t thicknesses) {
  std::vector<RevQuantity> q = {rev_quantity("porosity", "initial porosity"),
                                rev_quantity("effective_modulus_pa", "effective modulus E", "MPa", 1e-6),
                                rev_quantity("k_x", "k_x"), rev_quantity("k_y", "k_y")};
  for (RevQuantity& x : q) x.values.assign(thicknesses, {});
  return q;
}

std::vector<double> values_of(const ChamberObservables& o) { return {o.porosity, o.effective_modulus_pa, o.k_x, o.k_y}; }

std::string run_name(double thickness_m, std::uint32_t seed) { return fmt::format("T{:g}mm_seed{}", 1e3 * thickness_m, seed); }

}  // namespace

ChamberRunner make_chamber_runner(const std::string& engine) {
  // Bump the native generation when the kernel's chamber results change.
  if (engine == "native") return {"native graincal-chamber-1", [](const ChamberTest& t, const fs::path& dir) {
                                    return native::run_chamber(t, dir);
                                  }};
  if (engine == "liggghts") {
    auto liggghts = std::make_shared<liggghts::LiggghtsEngine>(liggghts::LiggghtsOptions{});
    return {"liggghts " + liggghts->version(), [liggghts](const ChamberTest& t, const fs::path& dir) {
              auto result = liggghts->run_chamber(t, dir);
              if (!result) throw std::runtime_error(result.error().message);
              return *result;
            }};
  }
  throw ConfigError(fmt::format("engine '{}' is not 'native' or 'liggghts'", engine));
}

RevStudy run_rev_study(const RevJob& job, const ChamberRunner& runner, const RevProgressFn& progress) {
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed_s = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  RevStudy study;
  study.job = job;
  std::vector<ChamberTest> tests;
  std::vector<KeptRun> kept;
  for (double t : job.thicknesses_m)
    for (std::uint32_t seed : job.packing_seeds) {
      ChamberTest test = job.base;
      test.chamber.thickness_m = t;
      test.packing_seed = seed;
      tests.push_back(test);
      KeptRun k;
      k.key = to_json(test).dump(1) + "\nengine " + runner.engine + "\n";
      k.folder = job.run_dir / "rev" / fmt::format("{}_{}", run_name(t, seed), hash_hex(k.key).substr(0, 8));
      kept.push_back(k);
      RevRun run;
      run.thickness_m = t;
      run.packing_seed = seed;
      run.folder = k.folder;
      study.runs.push_back(std::move(run));
    }
  // The work of a run grows with its grain count, so with the thickness: time left by thickness.
  // Read-back runs report first and leave the total.
  double work_total = 0, work_done = 0;
  for (const RevRun& r : study.runs) work_total += r.thickness_m;
  std::size_t finished = 0;
  KeptRunHooks hooks;
  hooks.accept = [&](std::size_t i, const nlohmann::json& json) {
    RevRun& run = study.runs[i];
    run.result = chamber_result_from_json(json);
    run.observables = observe_chamber(run.result, tests[i].chamber, job.analysis);
    return true;
  };
  hooks.simulate = [&](std::size_t i) { return to_json(runner.run(tests[i], kept[i].folder)); };
  hooks.finished = [&](std::size_t i) {
    RevRun& run = study.runs[i];
    run.ok = kept[i].ok;
    run.reused = kept[i].reused;
    run.error = kept[i].error;
    ++finished;
    if (run.reused) work_total -= run.thickness_m;
    else work_done += run.thickness_m;
    if (!progress) return;
    const double left_s = work_done > 0 ? elapsed_s() * (work_total - work_done) / work_done : 0;
    const std::string what =
        run.ok ? fmt::format("{} grains, porosity {:.4f}, E {:.4g} MPa, k_x {:.3f}, k_y {:.3f}{}", run.result.particle_count,
                             run.observables.porosity, 1e-6 * run.observables.effective_modulus_pa, run.observables.k_x,
                             run.observables.k_y,
                             run.reused ? " (reused)" : fmt::format(" ({:.1f} s)", run.result.wall_time_s))
               : "FAILED: " + run.error;
    progress(fmt::format("[rev] {}/{} T = {:g} mm seed {}: {}; {:.0f} s elapsed, about {:.0f} s left", finished,
                         study.runs.size(), 1e3 * run.thickness_m, run.packing_seed, what, elapsed_s(), left_s));
  };
  run_kept(kept, job.parallel_runs, hooks);

  std::vector<RevQuantity> quantities = empty_quantities(job.thicknesses_m.size());
  for (std::size_t i = 0; i < study.runs.size(); ++i) {
    const RevRun& run = study.runs[i];
    if (run.reused) ++study.reused;
    else ++study.simulated;
    if (!run.ok) {
      ++study.failed;
      continue;
    }
    const std::size_t t = i / job.packing_seeds.size();
    const std::vector<double> v = values_of(run.observables);
    for (std::size_t q = 0; q < quantities.size(); ++q)
      if (std::isfinite(v[q])) quantities[q].values[t].push_back(v[q]);
  }
  study.decision = decide_rev(job.thicknesses_m, std::move(quantities), job.significance, job.equivalence_margin);
  study.wall_time_s = elapsed_s();
  return study;
}

nlohmann::json RevStudy::to_json() const {
  nlohmann::json runs_json = nlohmann::json::array();
  for (const RevRun& r : runs) {
    nlohmann::json j = {{"thickness_m", r.thickness_m}, {"packing_seed", r.packing_seed}, {"folder", r.folder.string()},
                        {"ok", r.ok}, {"reused", r.reused}};
    if (!r.ok) j["error"] = r.error;
    else {
      const ChamberObservables& o = r.observables;
      j.update({{"particle_count", r.result.particle_count}, {"particle_mass_kg", r.result.particle_mass_kg},
                {"porosity", o.porosity}, {"effective_modulus_pa", o.effective_modulus_pa},
                {"unloading_constrained_modulus_pa", o.unloading_constrained_modulus_pa},
                {"unloading_lateral_ratio", o.unloading_lateral_ratio}, {"k_x", o.k_x}, {"k_y", o.k_y},
                {"peak_sigma_z_pa", o.peak_sigma_z_pa}, {"peak_strain", o.peak_strain},
                {"peak_force_balance_error", o.peak_force_balance_error}, {"steps", r.result.steps},
                {"step_moduli", [&] {
                   nlohmann::json m = nlohmann::json::array();
                   for (const StepModulus& x : o.step_moduli) m.push_back({{"sigma_z_pa", x.sigma_z_pa}, {"modulus_pa", x.modulus_pa}});
                   return m;
                 }()},
                {"wall_time_s", r.result.wall_time_s}});
    }
    runs_json.push_back(j);
  }
  nlohmann::json quantities = nlohmann::json::array();
  for (const RevQuantity& q : decision.quantities) {
    nlohmann::json per = nlohmann::json::array();
    for (std::size_t i = 0; i < decision.thicknesses_m.size(); ++i)
      per.push_back({{"thickness_m", decision.thicknesses_m[i]}, {"values", q.values[i]},
                     {"mean", q.statistics[i].mean}, {"standard_deviation", q.statistics[i].standard_deviation},
                     {"p_value_against_thickest", q.p_value[i]},
                     {"equivalence_p_value_against_thickest", q.equivalence_p_value[i]}});
    quantities.push_back({{"key", q.key}, {"per_thickness", per},
                          {"representative_from_m", decision.thicknesses_m[q.first_representative]},
                          {"seeds_to_decide", q.seeds_to_decide}});
  }
  return {{"name", job.name},
          {"engine", job.engine},
          {"runs", runs_json},
          {"quantities", quantities},
          {"rev_thickness_m", decision.rev_thickness_m()},
          {"rev_open_ended", decision.open_ended()},
          {"test", decision.test_description()},
          {"simulated_runs", simulated},
          {"reused_runs", reused},
          {"failed_runs", failed},
          {"wall_time_s", wall_time_s}};
}

std::string format_rev_study(const RevStudy& s) {
  const RevDecision& d = s.decision;
  std::string out = fmt::format("REV study '{}' on {}: {} runs ({} simulated, {} reused, {} failed) in {:.0f} s\n", s.job.name,
                                s.job.engine, s.runs.size(), s.simulated, s.reused, s.failed, s.wall_time_s);
  out += fmt::format("{:>8}", "T mm");
  for (const RevQuantity& q : d.quantities)
    out += fmt::format("  {:>34}", q.unit.empty() ? q.label : fmt::format("{} ({})", q.label, q.unit));
  out += "\n";
  for (std::size_t i = 0; i < d.thicknesses_m.size(); ++i) {
    out += fmt::format("{:>8g}", 1e3 * d.thicknesses_m[i]);
    for (const RevQuantity& q : d.quantities) {
      const MeanAndDeviation& m = q.statistics[i];
      out += fmt::format("  {:>9.4g} +- {:<7.2g} p {:<4.2f} eq {:<4.2f}", q.display_scale * m.mean,
                         q.display_scale * m.standard_deviation, q.p_value[i], q.equivalence_p_value[i]);
    }
    out += fmt::format("  (n = {})\n", d.quantities.front().values[i].size());
  }
  for (const RevQuantity& q : d.quantities) {
    out += fmt::format("  {}: representative from {:g} mm", q.label, 1e3 * d.thicknesses_m[q.first_representative]);
    // Beyond a hundred seeds the mean sits at the margin's edge: no study would run them.
    const double below_mm = q.first_representative > 0 ? 1e3 * d.thicknesses_m[q.first_representative - 1] : 0;
    if (q.seeds_to_decide > 100)
      out += fmt::format(" ({:g} mm lies just inside the margin: over a hundred seeds per thickness would be needed to "
                         "show the agreement)",
                         below_mm);
    else if (q.seeds_to_decide > 0)
      out += fmt::format(" ({:g} mm lies within the margin but scatters too widely: about {:g} seeds per thickness would "
                         "show the agreement)",
                         below_mm, q.seeds_to_decide);
    out += "\n";
  }
  out += fmt::format("Test: {}.\n", d.test_description());
  out += d.open_ended()
             ? fmt::format("REV: no thinner specimen matches the thickest ({:g} mm): the REV is at least {:g} mm ({:.1f} "
                           "grain diameters) and may lie beyond the series.\n",
                           1e3 * d.rev_thickness_m(), 1e3 * d.rev_thickness_m(),
                           d.rev_thickness_m() / (2 * s.job.base.sizes.mean_radius_m()))
             : fmt::format("REV: {:g} mm ({:.1f} grain diameters): from this thickness on every quantity agrees with the "
                           "thickest's within the margin.\n",
                           1e3 * d.rev_thickness_m(), d.rev_thickness_m() / (2 * s.job.base.sizes.mean_radius_m()));
  for (const RevRun& r : s.runs)
    if (!r.ok) out += fmt::format("  run T = {:g} mm seed {} failed: {}\n", 1e3 * r.thickness_m, r.packing_seed, r.error);
  return out;
}

void write_rev_files(const RevStudy& s) {
  const fs::path dir = s.job.run_dir;
  fs::create_directories(dir / "curves");
  write_text_file(dir / "rev.json", s.to_json().dump(2) + "\n");
  const RevDecision& d = s.decision;
  std::string table = "thickness_m,runs";
  for (const RevQuantity& q : d.quantities)
    table += fmt::format(",{0}_mean,{0}_sd,{0}_p_against_thickest,{0}_equivalence_p", q.key);
  table += "\n";
  for (std::size_t i = 0; i < d.thicknesses_m.size(); ++i) {
    table += fmt::format("{},{}", d.thicknesses_m[i], d.quantities.front().values[i].size());
    for (const RevQuantity& q : d.quantities)
      table += fmt::format(",{},{},{},{}", q.statistics[i].mean, q.statistics[i].standard_deviation, q.p_value[i],
                           q.equivalence_p_value[i]);
    table += "\n";
  }
  write_text_file(dir / "rev_table.csv", table);
  std::string runs = "thickness_m,packing_seed,ok,particle_count,porosity,effective_modulus_pa,k_x,k_y,peak_strain,wall_time_s\n";
  for (const RevRun& r : s.runs) {
    const ChamberObservables& o = r.observables;
    runs += r.ok ? fmt::format("{},{},1,{},{},{},{},{},{},{}\n", r.thickness_m, r.packing_seed, r.result.particle_count,
                               o.porosity, o.effective_modulus_pa, o.k_x, o.k_y, o.peak_strain, r.result.wall_time_s)
                 : fmt::format("{},{},0,,,,,,,\n", r.thickness_m, r.packing_seed);
    if (!r.ok) continue;
    std::string curve = "branch,volumetric_strain,sigma_z_pa,lateral_x_pa,lateral_y_pa\n";
    for (const auto& [name, b] : {std::pair{"loading", &o.loading}, std::pair{"unloading", &o.unloading}})
      for (std::size_t k = 0; k < b->size(); ++k)
        curve += fmt::format("{},{},{},{},{}\n", name, b->volumetric_strain[k], b->sigma_z_pa[k], b->lateral_x_pa[k],
                             b->lateral_y_pa[k]);
    write_text_file(dir / "curves" / (run_name(r.thickness_m, r.packing_seed) + ".csv"), curve);
  }
  write_text_file(dir / "rev_runs.csv", runs);

  // Per thickness along sigma_z (the per-step modulus's window centres): the seeds' mean and
  // standard deviation of k_x, k_y and the per-step modulus.
  fs::create_directories(dir / "profiles");
  const ChamberAnalysisSettings& a = s.job.analysis;
  const double target = s.job.base.protocol.target_pressure_pa;
  for (double t : s.job.thicknesses_m) {
    std::string profile = "sigma_z_pa,runs,k_x_mean,k_x_sd,k_y_mean,k_y_sd,step_modulus_mean_pa,step_modulus_sd_pa\n";
    for (double centre = a.seating_pressure_pa + 0.5 * a.step_pressure_pa; centre < target; centre += a.step_pressure_pa) {
      std::vector<double> kx, ky, modulus;
      for (const RevRun& r : s.runs) {
        if (r.thickness_m != t || !r.ok) continue;
        const LateralRatios k = lateral_ratios_at(r.observables.loading, centre);
        if (std::isfinite(k.k_x)) kx.push_back(k.k_x);
        if (std::isfinite(k.k_y)) ky.push_back(k.k_y);
        for (const StepModulus& m : r.observables.step_moduli)
          if (std::fabs(m.sigma_z_pa - centre) < 1e-6 * a.step_pressure_pa && std::isfinite(m.modulus_pa)) modulus.push_back(m.modulus_pa);
      }
      const MeanAndDeviation mx = mean_and_deviation(kx), my = mean_and_deviation(ky), mm = mean_and_deviation(modulus);
      profile += fmt::format("{},{},{},{},{},{},{},{}\n", centre, kx.size(), mx.mean, mx.standard_deviation, my.mean,
                             my.standard_deviation, mm.mean, mm.standard_deviation);
    }
    write_text_file(dir / "profiles" / fmt::format("T{:g}mm.csv", 1e3 * t), profile);
  }
}

}  // namespace graincal
