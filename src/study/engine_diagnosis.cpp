#include "study/engine_diagnosis.hpp"

#include <algorithm>
#include <fstream>
#include <limits>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <nlohmann/json.hpp>

#include "diagnosis/effects/registry.hpp"
#include "core/error.hpp"
#include "core/frame_compliance.hpp"
#include "core/wall_pressure.hpp"
#include "analysis/synthetic.hpp"
#include "io/instron.hpp"

namespace graincal::diagnosis {
namespace fs = std::filesystem;

ParamValues read_baseline(const fs::path& result_json) {
  ParamValues out;
  if (!fs::exists(result_json)) return out;
  std::ifstream in(result_json);
  const auto j = nlohmann::json::parse(in);
  for (const auto& p : j.at("parameters")) out[p.at("name").get<std::string>()] = p.at("value").get<double>();
  return out;
}

namespace {

// The lab's blank run: its frame (compliance_m_per_n, no toe) loaded to the highest target
// force at the first test's loading speed, recorded with Instron noise into `csv`, fitted and
// subtracted from every test as [apparatus] blank_test does. Returns the fitted frame.
FrameCompliance record_blank_test(CalibrationJob& lab, double compliance_m_per_n, std::uint32_t noise_seed,
                                  const std::string& command, const fs::path& csv) {
  FrameCompliance frame;
  frame.compliance_m_per_n = compliance_m_per_n;
  double max_force_n = 0;
  for (const auto& t : lab.tests) max_force_n = std::max(max_force_n, t.scenario.protocol.target_force_n);
  // Its own noise seed: the blank run's noise is not any specimen's.
  const std::uint32_t blank_seed = noise_seed + 7919;
  const Curve blank = add_instron_noise(
      blank_run_curve(frame, max_force_n, lab.tests.front().scenario.protocol.loading_speed_m_s), InstronNoise{}, blank_seed);
  write_instron_csv(csv, blank,
                    {{"Synthetic", "yes"},
                     {"Note", "SYNTHETIC DATA made by graincal's diagnosis self-check: a blank run (piston on the empty "
                              "base) of the synthetic lab's frame"},
                     {"Command", command.empty() ? "run_engine_self_check" : command},
                     {"Frame compliance (m/N)", fmt::format("{:.6g}", compliance_m_per_n)},
                     {"Noise seed", std::to_string(blank_seed)}});
  const FrameCompliance fitted = fit_blank_test(read_instron_csv(csv).curve, csv.string());
  for (auto& t : lab.tests) {
    t.blank_test_path = csv;
    t.frame = fitted;
    t.measured = subtract_frame(t.measured, fitted);
  }
  return fitted;
}

}  // namespace

void exclude_corrected_effects(const std::vector<TestCase>& tests, CandidateStageSettings& candidates) {
  for (const Effect& effect : effect_registry())
    if (std::string why = effect.corrected_in(tests); !why.empty() && !candidates.not_candidates.count(effect.name)) {
      candidates.not_candidates[effect.name] = "the data are corrected for it: " + why;
      candidates.corrected.insert(effect.name);
    }
}

SelfCheckResult run_engine_self_check(const CalibrationJob& job, Evaluator& evaluator, const ParamValues& truth,
                                      const EngineSelfCheckSettings& settings, const fs::path& out_dir) {
  const EngineDiagnosisModel probe(job, evaluator);
  const std::vector<PlannedCase> plan = self_check_plan(probe, settings.effects, settings.include_null, settings.withheld);

  // The lab shares the model's packing seed: its noise is the chaos between perturbed runs,
  // and every test's lab bed is that seed's fill (seeded synthetic_seed + test index, the
  // second test of a two-height job was a packing the model never filled).
  const bool shares_model_packing =
      job.packing_seeds.size() == 1 && settings.synthetic_seed == job.packing_seeds.front();
  SelfCheckResult result;
  for (const PlannedCase& planned : plan) {
    SelfCheckCase c;
    c.planted = planned.planted;
    c.withheld = planned.withheld;
    ParamValues values = truth;
    std::vector<std::string> engine_effects;
    const Effect* exact_effect = nullptr;  // carried by the lab's recording, not its simulation
    const ParamSpec* spec = nullptr;
    if (c.planted != "none") {
      const Effect& effect = find_effect(c.planted);
      spec = &effect.parameters.front();
      for (const auto& p : effect.parameters)
        values[p.name] = settings.planted_values.count(p.name) ? settings.planted_values.at(p.name) : p.example;
      c.parameter = spec->name;
      c.true_value = values.at(spec->name);
      if (effect.exact()) exact_effect = &effect;
      else engine_effects.push_back(c.planted);
    }
    // The synthetic lab: one fill per test on a seed the fit never uses, recorded as an
    // Instron would (laboratory clock, compliance in the travel, load and position noise).
    const fs::path case_dir = out_dir / (planned.withheld ? c.planted + "_withheld" : c.planted);
    fs::create_directories(case_dir);
    CalibrationJob lab = job;
    const auto scen = probe.scenarios(values, engine_effects);
    std::string lab_failure;  // a case whose lab cannot be simulated is reported, not fatal
    double lab_frame_compliance_m_per_n = 0;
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
      if (exact_effect) exact_effect->record_in_lab(recorded, values);
      lab_frame_compliance_m_per_n = recorded.compliance_m_per_n;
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
      } else if (job.tests[t].measured_bulk_density_kg_m3 > 0 && outcome.result->particle_mass_kg > 0) {
        // The job's lab weighs its levelled beds (weighed_mass_kg): so does the synthetic one.
        lab.tests[t].measured_bulk_density_kg_m3 =
            outcome.result->particle_mass_kg / (cross_section_area_m2(s.apparatus) * s.apparatus.fill_height_m);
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
    std::optional<FrameCompliance> blank_frame;
    if (settings.blank_test && lab_frame_compliance_m_per_n > 0)
      blank_frame = record_blank_test(lab, lab_frame_compliance_m_per_n, case_noise_seed(settings.noise_seed, c.planted),
                                      settings.command, case_dir / "blank.csv");
    EngineDiagnosisModel model(lab, evaluator);
    const TestSet measured = measured_test_set(lab);
    DiagnosisSettings ds = case_settings(settings.diagnosis, planned);
    exclude_corrected_effects(lab.tests, ds.candidates);  // what this lab's blank test corrects
    ds.baseline.refit = true;
    ParamValues start;
    for (const auto& p : model.baseline_parameters()) start[p.name] = truth.count(p.name) ? truth.at(p.name) : p.absent;
    if (settings.fit_lab) {
      CalibrationJob fit_job = lab;
      fit_job.run_dir = case_dir / "fit";
      const ParamValues fitted = settings.fit_lab(fit_job);
      std::vector<std::string> parts;
      for (auto& [name, value] : start)
        if (const auto it = fitted.find(name); it != fitted.end()) {
          value = it->second;
          parts.push_back(fmt::format("{}={:.4g}", name, value));
        }
      c.started_from = "the lab's fit: " + fmt::format("{}", fmt::join(parts, ", "));
    }
    if (settings.noise_probe_replicates > 0)
      model.measure_noise(start, settings.noise_probe_replicates,
                          shares_model_packing ? EngineDiagnosisModel::NoiseSource::perturbations
                                               : EngineDiagnosisModel::NoiseSource::packings);
    const DiagnosisResult d = diagnose(model, measured, start, ds);
    if (settings.write_case_report) settings.write_case_report(d, case_dir / "report");
    score_case(c, d, spec);
    // 2 %: the blank fit's bar (tests/unit/test_blank_test.cpp recovers the frame within it).
    if (blank_frame && ds.candidates.corrected.count(c.planted))
      score_corrected_case(c, "blank test", blank_frame->compliance_m_per_n, 0.02);
    // The truth on the model's side: the planted values, the engine-run effect (compliance
    // is the lab's series spring, an exact transform of the prediction).
    score_truth(c, d, model, measured, values, c.planted == "none" ? std::vector<std::string>{}
                                                                    : std::vector<std::string>{c.planted});
    result.cases.push_back(std::move(c));
  }
  return result;
}

}  // namespace graincal::diagnosis
