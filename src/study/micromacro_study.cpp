#include "study/micromacro_study.hpp"

#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "core/hash.hpp"
#include "core/text_file.hpp"
#include "core/error.hpp"
#include "liggghts/engine.hpp"
#include "native/triaxial.hpp"
#include "study/liggghts_frames.hpp"

namespace graincal {
namespace {

namespace fs = std::filesystem;

// Bump when the native triaxial run's results change.
constexpr const char* kEngine = "native graincal-triaxial-1";
// Bump when the LIGGGHTS triaxial deck or its reader change what a case gives.
constexpr const char* kLiggghtsGeneration = "graincal-triaxial-deck-1";

// One case's run on the job's engine. On LIGGGHTS the case starts from the native run's own
// first stage (native::jammed_gas: the same random gas, compacted affinely to a fifth of the
// pressure), so both engines take the same grains from there (liggghts/triaxial_deck.hpp).
struct TriaxialRunner {
  std::string engine;  // for the cases' keys and micromacro.json
  std::function<TriaxialResult(const TriaxialTest&, const fs::path&)> run;
};

TriaxialRunner make_triaxial_runner(const std::string& engine) {
  if (engine == "native")
    return {kEngine, [](const TriaxialTest& t, const fs::path& dir) { return native::run_triaxial(t, dir); }};
  if (engine == "liggghts") {
    auto liggghts = std::make_shared<liggghts::LiggghtsEngine>(liggghts::LiggghtsOptions{});
    return {fmt::format("liggghts {} {} from {}", liggghts->version(), kLiggghtsGeneration, kEngine),
            [liggghts](const TriaxialTest& t, const fs::path& dir) {
              const TriaxialPacking start = native::jammed_gas(t);
              auto result = liggghts->run_triaxial(t, start, dir / "liggghts");
              if (!result) throw std::runtime_error(result.error().message);
              write_liggghts_pvd(dir / "liggghts" / liggghts::kVtkDir, result->timestep_s);
              return *result;
            }};
  }
  throw ConfigError(fmt::format("engine '{}' is not 'native' or 'liggghts'", engine));
}

std::string case_name(double kn, double ratio) { return fmt::format("kn{:g}_ratio{:g}", kn, ratio); }

TriaxialTest case_test(const MicroMacroJob& job, double kn, double ratio) {
  TriaxialTest t = job.base;
  t.contact.normal_stiffness_n_per_m = kn;
  t.contact.stiffness_ratio = ratio;
  return t;
}

}  // namespace

double MicroMacroCase::dimensionless(double youngs_modulus_pa) const {
  return youngs_modulus_pa * result.isotropic.mean_radius_m / (2 * normal_stiffness_n_per_m);
}

MicroMacroStudy run_micromacro_study(const MicroMacroJob& job, const std::function<void(const std::string&)>& progress) {
  MicroMacroStudy study;
  study.job = job;
  const TriaxialRunner runner = make_triaxial_runner(job.engine);
  study.engine = runner.engine;
  std::vector<KeptRun> runs;
  for (double kn : job.normal_stiffnesses_n_per_m)
    for (double ratio : job.stiffness_ratios) {
      MicroMacroCase c;
      c.normal_stiffness_n_per_m = kn;
      c.stiffness_ratio = ratio;
      study.cases.push_back(c);
      KeptRun run;
      run.key = to_json(case_test(job, kn, ratio)).dump(1) + "\nengine " + runner.engine + "\n";
      run.folder = job.run_dir / "cases" / fmt::format("{}_{}", case_name(kn, ratio), hash_hex(run.key).substr(0, 8));
      runs.push_back(run);
    }
  KeptRunTally tally(runs.size(), job.parallel_runs);
  KeptRunHooks hooks;
  hooks.accept = [&](std::size_t i, const nlohmann::json& json) {
    MicroMacroCase& c = study.cases[i];
    const TriaxialTest t = case_test(job, c.normal_stiffness_n_per_m, c.stiffness_ratio);
    c.result = triaxial_result_from_json(json);
    const double scale = contact_strain_scale(t);
    c.measured = initial_slopes(c.result.loading, t.protocol.strain_window_start * scale, t.protocol.strain_window * scale);
    const TriaxialState& s = c.result.isotropic;
    const double n = static_cast<double>(s.contacts), kt = t.contact.tangential_stiffness_n_per_m();
    c.voigt = voigt_estimate(n, s.volume_m3, s.mean_radius_m, c.normal_stiffness_n_per_m, kt);
    c.best_fit = best_fit_estimate(n, s.volume_m3, s.mean_radius_m, c.normal_stiffness_n_per_m, kt);
    return std::isfinite(c.measured.youngs_modulus_pa) && std::isfinite(c.measured.poisson_ratio);
  };
  hooks.simulate = [&](std::size_t i) {
    const MicroMacroCase& c = study.cases[i];
    return to_json(runner.run(case_test(job, c.normal_stiffness_n_per_m, c.stiffness_ratio), runs[i].folder));
  };
  hooks.finished = [&](std::size_t i) {
    const KeptRun& run = runs[i];
    const MicroMacroCase& c = study.cases[i];
    tally.finished(run);
    if (!progress) return;
    const std::string what =
        run.ok ? fmt::format("E r/2k_n {:.4f} (Voigt {:.4f}, best fit {:.4f}), nu {:.3f} ({:.3f}, {:.3f}); Z {:.2f}, solid {:.3f}{}",
                             c.dimensionless(c.measured.youngs_modulus_pa), c.dimensionless(c.voigt.youngs_modulus_pa),
                             c.dimensionless(c.best_fit.youngs_modulus_pa), c.measured.poisson_ratio, c.voigt.poisson_ratio,
                             c.best_fit.poisson_ratio, c.result.isotropic.coordination, c.result.isotropic.solid_fraction,
                             run.reused ? " (reused)" : fmt::format(" ({:.1f} s)", c.result.wall_time_s))
               : "FAILED: " + run.error;
    progress(fmt::format("[micromacro] {}/{} k_n {:g} N/m, k_t/k_n {:g}: {}; {:.0f} s elapsed, about {:.0f} s left", tally.done(),
                         runs.size(), c.normal_stiffness_n_per_m, c.stiffness_ratio, what, tally.elapsed_s(), tally.left_s()));
  };
  run_kept(runs, job.parallel_runs, hooks);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    study.cases[i].run = runs[i];
    if (runs[i].reused) ++study.reused;
    else ++study.simulated;
    if (!runs[i].ok) ++study.failed;
  }
  std::vector<double> stiffnesses = job.normal_stiffnesses_n_per_m;
  stiffnesses.push_back(0);
  for (double kn : stiffnesses) {
    MicroMacroDeviation d;
    d.normal_stiffness_n_per_m = kn;
    for (const MicroMacroCase& c : study.cases) {
      if (!c.run.ok || (kn != 0 && c.normal_stiffness_n_per_m != kn)) continue;
      ++d.cases;
      const double e = c.dimensionless(c.measured.youngs_modulus_pa);
      d.voigt_modulus += std::pow(e - c.dimensionless(c.voigt.youngs_modulus_pa), 2);
      d.best_fit_modulus += std::pow(e - c.dimensionless(c.best_fit.youngs_modulus_pa), 2);
      d.voigt_poisson += std::pow(c.measured.poisson_ratio - c.voigt.poisson_ratio, 2);
      d.best_fit_poisson += std::pow(c.measured.poisson_ratio - c.best_fit.poisson_ratio, 2);
    }
    for (double* v : {&d.voigt_modulus, &d.best_fit_modulus, &d.voigt_poisson, &d.best_fit_poisson})
      *v = d.cases ? std::sqrt(*v / static_cast<double>(d.cases)) : NAN;
    study.deviations.push_back(d);
  }
  study.wall_time_s = tally.elapsed_s();
  return study;
}

nlohmann::json MicroMacroStudy::to_json() const {
  nlohmann::json cases_json = nlohmann::json::array();
  for (const MicroMacroCase& c : cases) {
    nlohmann::json j = {{"normal_stiffness_n_per_m", c.normal_stiffness_n_per_m}, {"stiffness_ratio", c.stiffness_ratio},
                        {"folder", c.run.folder.string()}, {"ok", c.run.ok}, {"reused", c.run.reused}};
    if (!c.run.ok) j["error"] = c.run.error;
    else {
      const TriaxialState& s = c.result.isotropic;
      j.update({{"youngs_modulus_pa", c.measured.youngs_modulus_pa}, {"poisson_ratio", c.measured.poisson_ratio},
                {"dimensionless_modulus", c.dimensionless(c.measured.youngs_modulus_pa)},
                {"voigt", {{"youngs_modulus_pa", c.voigt.youngs_modulus_pa}, {"poisson_ratio", c.voigt.poisson_ratio},
                           {"dimensionless_modulus", c.dimensionless(c.voigt.youngs_modulus_pa)}}},
                {"best_fit", {{"youngs_modulus_pa", c.best_fit.youngs_modulus_pa}, {"poisson_ratio", c.best_fit.poisson_ratio},
                              {"dimensionless_modulus", c.dimensionless(c.best_fit.youngs_modulus_pa)}}},
                {"slope_points", c.measured.points}, {"particle_count", c.result.particle_count},
                {"contacts", s.contacts}, {"coordination", s.coordination}, {"solid_fraction", s.solid_fraction},
                {"volume_m3", s.volume_m3}, {"mean_radius_m", s.mean_radius_m},
                {"compaction_steps", c.result.compaction_steps}, {"loading_steps", c.result.loading_steps},
                {"wall_time_s", c.result.wall_time_s}});
    }
    cases_json.push_back(j);
  }
  nlohmann::json deviation_json = nlohmann::json::array();
  for (const MicroMacroDeviation& d : deviations)
    deviation_json.push_back({{"normal_stiffness_n_per_m", d.normal_stiffness_n_per_m == 0 ? nlohmann::json("all") : nlohmann::json(d.normal_stiffness_n_per_m)},
                              {"cases", d.cases},
                              {"rms_dimensionless_modulus", {{"voigt", d.voigt_modulus}, {"best_fit", d.best_fit_modulus}}},
                              {"rms_poisson_ratio", {{"voigt", d.voigt_poisson}, {"best_fit", d.best_fit_poisson}}}});
  return {{"name", job.name},        {"engine", engine},          {"cases", cases_json}, {"rms_deviation", deviation_json},
          {"simulated_runs", simulated}, {"reused_runs", reused}, {"failed_runs", failed}, {"wall_time_s", wall_time_s}};
}

std::string format_micromacro_study(const MicroMacroStudy& s) {
  std::string out = fmt::format("micro-macro study '{}' ({}, {} grains, {:g} kPa): {} cases ({} simulated, {} reused, {} failed) in {:.0f} s\n",
                                s.job.name, s.job.engine, s.job.base.specimen.particle_count, 1e-3 * s.job.base.protocol.confining_pressure_pa,
                                s.cases.size(), s.simulated, s.reused, s.failed, s.wall_time_s);
  out += fmt::format("{:>10} {:>7} {:>6} {:>6} | {:>9} {:>9} {:>9} | {:>7} {:>7} {:>7}\n", "k_n N/m", "k_t/k_n", "Z", "solid",
                     "Er/2k_n", "Voigt", "best fit", "nu", "Voigt", "best fit");
  for (const MicroMacroCase& c : s.cases) {
    if (!c.run.ok) {
      out += fmt::format("{:>10g} {:>7g}  failed: {}\n", c.normal_stiffness_n_per_m, c.stiffness_ratio, c.run.error);
      continue;
    }
    out += fmt::format("{:>10g} {:>7g} {:>6.3f} {:>6.4f} | {:>9.4f} {:>9.4f} {:>9.4f} | {:>7.3f} {:>7.3f} {:>7.3f}\n",
                       c.normal_stiffness_n_per_m, c.stiffness_ratio, c.result.isotropic.coordination,
                       c.result.isotropic.solid_fraction, c.dimensionless(c.measured.youngs_modulus_pa),
                       c.dimensionless(c.voigt.youngs_modulus_pa), c.dimensionless(c.best_fit.youngs_modulus_pa),
                       c.measured.poisson_ratio, c.voigt.poisson_ratio, c.best_fit.poisson_ratio);
  }
  out += "RMS deviation of the simulation from each formula:\n";
  for (const MicroMacroDeviation& d : s.deviations)
    out += fmt::format("  {:<14} ({} cases): E r/2k_n  Voigt {:.4f}, best fit {:.4f};  nu  Voigt {:.3f}, best fit {:.3f}\n",
                       d.normal_stiffness_n_per_m == 0 ? std::string("all k_n") : fmt::format("k_n {:g} N/m", d.normal_stiffness_n_per_m),
                       d.cases, d.voigt_modulus, d.best_fit_modulus, d.voigt_poisson, d.best_fit_poisson);
  return out;
}

void write_micromacro_files(const MicroMacroStudy& s) {
  const fs::path dir = s.job.run_dir;
  fs::create_directories(dir / "curves");
  write_text_file(dir / "micromacro.json", s.to_json().dump(2) + "\n");
  std::string table =
      "normal_stiffness_n_per_m,stiffness_ratio,ok,contacts,coordination,solid_fraction,youngs_modulus_pa,poisson_ratio,"
      "dimensionless_modulus,voigt_dimensionless_modulus,best_fit_dimensionless_modulus,voigt_poisson_ratio,best_fit_poisson_ratio\n";
  for (const MicroMacroCase& c : s.cases) {
    if (!c.run.ok) {
      table += fmt::format("{},{},0,,,,,,,,,,\n", c.normal_stiffness_n_per_m, c.stiffness_ratio);
      continue;
    }
    const TriaxialState& st = c.result.isotropic;
    table += fmt::format("{},{},1,{},{},{},{},{},{},{},{},{},{}\n", c.normal_stiffness_n_per_m, c.stiffness_ratio, st.contacts,
                         st.coordination, st.solid_fraction, c.measured.youngs_modulus_pa, c.measured.poisson_ratio,
                         c.dimensionless(c.measured.youngs_modulus_pa), c.dimensionless(c.voigt.youngs_modulus_pa),
                         c.dimensionless(c.best_fit.youngs_modulus_pa), c.voigt.poisson_ratio, c.best_fit.poisson_ratio);
    const TriaxialSeries& l = c.result.loading;
    std::string curve = "axial_strain,lateral_strain_x,lateral_strain_y,axial_stress_pa,lateral_stress_x_pa,lateral_stress_y_pa\n";
    for (std::size_t k = 0; k < l.size(); ++k)
      curve += fmt::format("{},{},{},{},{},{}\n", l.axial_strain[k], l.lateral_strain_x[k], l.lateral_strain_y[k],
                           l.axial_stress_pa[k], l.lateral_stress_x_pa[k], l.lateral_stress_y_pa[k]);
    write_text_file(dir / "curves" / (case_name(c.normal_stiffness_n_per_m, c.stiffness_ratio) + ".csv"), curve);
  }
  write_text_file(dir / "micromacro_table.csv", table);
}

}  // namespace graincal
