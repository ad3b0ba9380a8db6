#include "analysis/engine_diagnosis.hpp"

#include <fstream>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "analysis/diagnosis_report.hpp"
#include "analysis/effects/registry.hpp"
#include "core/error.hpp"
#include "core/wall_pressure.hpp"
#include "fit/synthetic.hpp"
#include "io/instron.hpp"

namespace graincal::diagnosis {
namespace fs = std::filesystem;

DiagnosisSettings dem_diagnosis_settings(int evaluations) {
  DiagnosisSettings s;
  s.optimizer.algorithm = "lm";  // noise-robust on DEM curves (fit/least_squares.hpp)
  s.optimizer.max_evaluations = evaluations;
  s.optimizer.relative_x_tolerance = 1e-3;
  s.optimizer.relative_f_tolerance = 1e-4;
  s.optimizer.initial_step = 0.15;
  // Held out (by test with two or more tests, else fit loading and predict unloading) only
  // for the leaders: each fold fit costs a candidate fit of DEM runs.
  s.holdout = HoldoutMode::automatic;
  s.holdout_leaders = 2;
  // ...reported, not deciding: in the LIGGGHTS shape self-check the clump refit on the loading
  // branch alone (12 predictions) predicted the unloading 30 % worse than the sphere did, while
  // on all the data it closed 73 % of the gap at aspect 1.608 against the planted 1.6.
  s.holdout_vetoes = false;
  s.jacobian_step = 0.05;
  s.pair_pool = 2;  // at most one pair: each fit costs `evaluations` DEM predictions
  // No pruning by signature: the baseline refit compensates a missing effect (in the CI-scale
  // compliance case G fell from 11 to 5.9 MPa) and flips the residual signs the signature
  // predicts, so pruning rejected the planted effect. With 3-5 supported candidates every
  // one is fitted.
  s.prune_by_signature = false;
  s.packing_effect_scan_points = 4;
  s.baseline_max_evaluations = 2 * evaluations;
  s.project_candidates_on_baseline = true;
  s.refit_from_projected_baseline = true;
  s.scan_every_effect = true;
  s.scan_steps_baseline = true;
  s.leader_polish_count = 2;
  s.leader_polish_evaluations = evaluations;
  // With the band measured by the noise probe (kNoiseProbeReplicates) a noisy observable
  // counts for less; with each prediction's two-replicate band the weights scattered with it
  // (the LIGGGHTS null case flagged a gap).
  s.segments.weigh_observables_by_noise = true;
  // ...and a precise one for more, up to its test's whole curve: a fill-only observable (the
  // bulk density of a weighed sample) is what tells a clump bed from a sphere bed (the LIGGGHTS
  // shape self-check: bulk density 48 bands off steered the aspect scan to 1.608 against 1.6).
  // On an unseen lab packing this made a new fill's chance match count: the packing lottery
  // (DiagnosisSettings::packing_lottery) is the control.
  s.segments.max_observable_noise_weight = std::numeric_limits<double>::infinity();
  return s;
}

ParamValues read_baseline(const fs::path& result_json) {
  ParamValues out;
  if (!fs::exists(result_json)) return out;
  std::ifstream in(result_json);
  const auto j = nlohmann::json::parse(in);
  for (const auto& p : j.at("parameters")) out[p.at("name").get<std::string>()] = p.at("value").get<double>();
  return out;
}

SelfCheckResult run_engine_self_check(const CalibrationJob& job, Evaluator& evaluator, const ParamValues& truth,
                                      const EngineSelfCheckSettings& settings, const fs::path& out_dir) {
  const EngineDiagnosisModel probe(job, evaluator);
  const std::vector<std::string> planted = planted_cases(probe, settings.effects, settings.include_null);

  // The lab shares the model's packing seed: its noise is the chaos between perturbed runs,
  // and every test's lab bed is that seed's fill (seeded synthetic_seed + test index, the
  // second test of a two-height job was a packing the model never filled).
  const bool shares_model_packing =
      job.packing_seeds.size() == 1 && settings.synthetic_seed == job.packing_seeds.front();
  SelfCheckResult result;
  for (std::size_t i = 0; i < planted.size(); ++i) {
    SelfCheckCase c;
    c.planted = planted[i];
    ParamValues values = truth;
    std::vector<std::string> engine_effects;
    double compliance = 0;
    const ParamSpec* spec = nullptr;
    if (c.planted != "none") {
      const Effect& effect = find_effect(c.planted);
      spec = &effect.parameters.front();
      for (const auto& p : effect.parameters)
        values[p.name] = settings.planted_values.count(p.name) ? settings.planted_values.at(p.name) : p.example;
      c.parameter = spec->name;
      c.true_value = values.at(spec->name);
      if (effect.exact_transform) compliance = values.at("compliance");  // the lab's series spring
      else engine_effects.push_back(c.planted);
    }
    // The synthetic lab: one fill per test on a seed the fit never uses, recorded as an
    // Instron would (laboratory clock, compliance in the travel, load and position noise).
    const fs::path case_dir = out_dir / c.planted;
    fs::create_directories(case_dir);
    CalibrationJob lab = job;
    const auto scen = probe.scenarios(values, engine_effects);
    std::string lab_failure;  // a case whose lab cannot be simulated is reported, not fatal
    for (std::size_t t = 0; t < job.tests.size(); ++t) {
      Scenario s = scen[t].front();
      s.packing_seed = shares_model_packing ? settings.synthetic_seed
                                            : settings.synthetic_seed + static_cast<std::uint32_t>(t);
      auto outcome = evaluator.run_all({s}).front();
      if (!outcome.result) {
        lab_failure = fmt::format("the synthetic lab run of test {} failed: {}", job.tests[t].name,
                                  outcome.result.error().message);
        break;
      }
      Scenario recorded = s;
      recorded.compliance_m_per_n += compliance;
      const std::uint32_t noise_seed = case_noise_seed(settings.noise_seed, c.planted);
      const Curve curve = add_instron_noise(laboratory_curve(*outcome.result, recorded), InstronNoise{}, noise_seed);
      const fs::path csv = case_dir / (job.tests[t].name + ".csv");
      write_instron_csv(csv, curve,
                        {{"Synthetic", "yes"},
                         {"Note", "SYNTHETIC DATA made by graincal's diagnosis self-check, not measured in a laboratory"},
                         {"Command", settings.command.empty() ? "run_engine_self_check" : settings.command},
                         {"Planted effect", c.planted == "none" ? "none"
                                                                : fmt::format("{} {}={:.6g}", c.planted, c.parameter, c.true_value)},
                         {"Packing seed", std::to_string(s.packing_seed)},
                         {"Noise seed", std::to_string(noise_seed)},
                         {"Engine", outcome.result->engine + " " + outcome.result->engine_version}});
      if (settings.measure_wall_forces) {
        lab.tests[t].measured_lateral_pressure_ratio = lateral_pressure_ratio_loading(outcome.result->series, s.apparatus);
        lab.tests[t].measured_base_to_piston_ratio = base_to_piston_ratio_loading(outcome.result->series);
        std::ofstream(case_dir / (job.tests[t].name + ".wall.txt"))
            << fmt::format("# SYNTHETIC: what the lab's wall and base load cells read (noise-free), with {}\n"
                           "lateral_pressure_ratio = {:.6g}\nbase_to_piston_ratio = {:.6g}\n",
                           c.planted, lab.tests[t].measured_lateral_pressure_ratio,
                           lab.tests[t].measured_base_to_piston_ratio);
      }
      const InstronData data = read_instron_csv(csv);
      lab.tests[t].measurement_path = csv;
      // A bed of known mass ends where it settles: the lab measures that height (strains and
      // bulk density are taken against it), not the apparatus's nominal fill height. Unset,
      // the null case on a 60 mm LIGGGHTS bed flagged peak strain at -3.7 bands.
      if (s.sample_mass_kg > 0 && outcome.result->bed_height_after_fill_m > 0) {
        lab.tests[t].scenario.apparatus.fill_height_m = outcome.result->bed_height_after_fill_m;
        // The lab weighs what it filled (whole grains, not the nominal mass).
        lab.tests[t].measured_bulk_density_kg_m3 =
            outcome.result->particle_mass_kg / (cross_section_area_m2(s.apparatus) * outcome.result->bed_height_after_fill_m);
      }
      lab.tests[t].measured = data.curve;
      lab.tests[t].measured_is_synthetic = data.synthetic;
    }
    if (!lab_failure.empty()) {
      c.diagnosed = "lab run failed";
      c.verdict = lab_failure;
      result.cases.push_back(std::move(c));
      continue;
    }
    EngineDiagnosisModel model(lab, evaluator);
    const TestSet measured = measured_test_set(lab);
    DiagnosisSettings ds = settings.diagnosis;
    ds.refit_baseline = true;
    ParamValues start;
    for (const auto& p : model.baseline_parameters()) start[p.name] = truth.count(p.name) ? truth.at(p.name) : p.absent;
    if (settings.noise_probe_replicates > 0)
      model.measure_noise(start, settings.noise_probe_replicates,
                          shares_model_packing ? EngineDiagnosisModel::NoiseSource::perturbations
                                               : EngineDiagnosisModel::NoiseSource::packings);
    const DiagnosisResult d = diagnose(model, measured, start, ds);
    write_report(d, case_dir / "report");
    score_case(c, d, spec);
    // The truth on the model's side: the planted values, the engine-run effect (compliance
    // is the lab's series spring, an exact transform of the prediction).
    score_truth(c, d, model, measured, values, c.planted == "none" ? std::vector<std::string>{}
                                                                    : std::vector<std::string>{c.planted});
    result.cases.push_back(std::move(c));
  }
  return result;
}

}  // namespace graincal::diagnosis
