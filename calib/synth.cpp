// calib synth scenario.toml: make a synthetic Bluehill-style CSV at chosen parameters.
#include <iostream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "core/error.hpp"
#include "core/job.hpp"
#include "core/scenario_json.hpp"
#include "core/version.hpp"
#include "core/wall_pressure.hpp"
#include "evaluate/checks.hpp"
#include "evaluate/engines.hpp"
#include "evaluate/evaluator.hpp"
#include "analysis/synthetic.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"
#include "io/units.hpp"

namespace graincal::cli {

void register_synth(CLI::App& app) {
  struct Options {
    std::string scenario_file, out, engine = "liggghts", work = "runs/synth";
    std::vector<std::string> sets;
    unsigned seed = 101, noise_seed = 1;
    int mpi_ranks = 1, replicates = 1;
    bool no_noise = false;
    std::vector<std::string> argv;
  };
  auto options = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("synth", "simulate a test at chosen parameters and write it as an Instron CSV, "
                                          "labelled synthetic");
  cmd->add_option("scenario", options->scenario_file, "scenario (TOML: material, apparatus, protocol, particles, numerics)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out, "CSV to write")->required();
  cmd->add_option("--set", options->sets, "TARGET=VALUE, e.g. particle.shear_modulus_pa=11e6 (repeatable)");
  cmd->add_option("--seed", options->seed, "packing seed (use seeds a fit never uses, as real data are)");
  cmd->add_option("--noise-seed", options->noise_seed, "seed of the Instron-like noise");
  cmd->add_flag("--no-noise", options->no_noise, "write the clean curve");
  cmd->add_option("--engine", options->engine, "liggghts or native");
  cmd->add_option("--mpi", options->mpi_ranks, "MPI ranks for LIGGGHTS");
  cmd->add_option("--replicates", options->replicates,
                  "average this many perturbation replicates of the packing (the expected curve, not one chaotic run)");
  cmd->add_option("--work", options->work, "run folder (cached)");
  cmd->callback([options] {
    run_command([&] {
      Scenario s = load_scenario_file(options->scenario_file);
      std::vector<std::string> set_text;
      for (const auto& assignment : options->sets) {
        const auto eq = assignment.find('=');
        if (eq == std::string::npos) throw ConfigError(fmt::format("--set '{}': expected TARGET=VALUE", assignment));
        const std::string target = assignment.substr(0, eq);
        const std::string text = assignment.substr(eq + 1);
        // A plain SI number, or a quantity in the target's unit ("15 MPa").
        const std::string unit = target_unit(target);
        const auto quantity = parse_quantity(text, unit);
        double value = 0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != text.size() || text.empty()) {
          if (unit == "1" || !quantity)
            throw ConfigError(fmt::format("--set '{}': '{}' is not a number{}", assignment, text,
                                          unit == "1" || quantity ? "" : " (" + quantity.error() + ")"));
          value = *quantity;
        }
        set_target(s, target, value);
        set_text.push_back(fmt::format("{}={:.6g}", target, value));
      }
      s.packing_seed = options->seed;
      const auto engine = make_engine(options->engine, options->mpi_ranks, options->work);
      ProgressBoard board(std::cerr);
      Evaluator evaluator(*engine, options->work, 2, &board);
      std::vector<Scenario> runs;
      for (int k = 0; k < std::max(1, options->replicates); ++k) {
        runs.push_back(s);
        runs.back().perturbation = static_cast<std::uint32_t>(k);
      }
      std::vector<Curve> curves;
      double lateral_ratio = 0, base_ratio = 0;  // means over the runs
      SimulationResult r;
      for (auto& outcome : evaluator.run_all(runs)) {
        if (!outcome.result) {
          std::cerr << "error: the simulation failed: " << outcome.result.error().message << "\n";
          set_exit_code(1);
          return;
        }
        r = *outcome.result;
        curves.push_back(laboratory_curve(r, s));
        lateral_ratio += lateral_pressure_ratio_loading(r.series, s.apparatus) / static_cast<double>(runs.size());
        base_ratio += base_to_piston_ratio_loading(r.series) / static_cast<double>(runs.size());
      }
      Curve curve = average_laboratory_curves(curves, s);
      const InstronNoise noise;
      if (!options->no_noise) curve = add_instron_noise(curve, noise, options->noise_seed);
      const RunChecks checks = check_run(s, r);
      HeaderLines header = {
          {"Synthetic", "yes"},
          {"Note", "SYNTHETIC DATA made by graincal, not measured in a laboratory"},
          {"Command", fmt::format("calib synth {} --out {} --seed {} --replicates {} --noise-seed {} --engine {}{}{}",
                                  options->scenario_file, options->out, options->seed, options->replicates,
                                  options->noise_seed, options->engine,
                                  options->no_noise ? " --no-noise" : "",
                                  set_text.empty() ? "" : " --set " + fmt::format("{}", fmt::join(set_text, " --set ")))},
          {"Parameters", fmt::format("G={:.6g} Pa; nu={:.6g}; rho={:.6g} kg/m3; pp: c_r={:.6g} mu_s={:.6g} mu_r={:.6g}; "
                                     "pw: c_r={:.6g} mu_s={:.6g} mu_r={:.6g}; compliance={:.6g} m/N",
                                     s.material.particle.shear_modulus_pa, s.material.particle.poisson_ratio,
                                     s.material.particle.density_kg_m3, s.material.particle_particle.restitution,
                                     s.material.particle_particle.static_friction, s.material.particle_particle.rolling_friction,
                                     s.material.particle_wall.restitution, s.material.particle_wall.static_friction,
                                     s.material.particle_wall.rolling_friction, s.compliance_m_per_n)},
          {"Packing seed", std::to_string(options->seed)},
          {"Perturbation replicates averaged", std::to_string(std::max(1, options->replicates))},
          {"Noise", options->no_noise ? "none"
                                      : fmt::format("load {} of reading (Gaussian), position +-{} mm (uniform), {} Hz",
                                                    noise.load_relative, noise.position_absolute_m * 1e3, noise.sampling_hz)},
          {"Engine", r.engine + " " + r.engine_version},
          {"Grains", std::to_string(r.particle_count)},
          {"Sample mass (g)", fmt::format("{:.3f}", r.particle_mass_kg * 1e3)},
          {"Fill porosity", fmt::format("{:.4f}", r.fill_porosity)},
          // What an instrumented side wall would read ([[test]] lateral_pressure_ratio).
          {"Lateral pressure ratio K (loading above half the target, noise-free)", fmt::format("{:.4f}", lateral_ratio)},
          // What a load cell under the base would read ([[test]] base_to_piston_ratio).
          {"Base-to-piston force ratio (loading above half the target, noise-free)", fmt::format("{:.4f}", base_ratio)},
          {"graincal commit", graincal_git_commit()},
      };
      // A bed filled by mass settles to its own height: the lab measures it ([[test]]
      // fill_height_m, and with sample_mass_kg the bulk density that calib diagnose compares).
      if (r.bed_height_after_fill_m > 0)
        header.insert(header.end() - 1, {"Bed height after filling (mm)", fmt::format("{:.3f}", r.bed_height_after_fill_m * 1e3)});
      write_instron_csv(options->out, curve, header);
      std::cout << fmt::format("wrote {} ({} samples, {} grains, porosity {:.3f}, max overlap {:.1f} % of radius)\n",
                               options->out, curve.size(), r.particle_count, r.fill_porosity, 100 * r.max_overlap_ratio);
      for (const auto& w : checks.warnings) std::cout << "  warning: " << w << "\n";
    });
  });
}

}  // namespace graincal::cli
