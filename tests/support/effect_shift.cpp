#include "support/effect_shift.hpp"

#include <algorithm>
#include <iostream>
#include <stdexcept>

#include <fmt/format.h>

#include "diagnosis/effects/registry.hpp"
#include "evaluate/engines.hpp"
#include "io/config.hpp"
#include "study/engine_diagnosis_model.hpp"

namespace graincal::test_support {

CalibrationJob ci_effect_job(const std::string& name, const std::string& engine, std::vector<std::uint32_t> seeds) {
  CalibrationJob job;
  job.name = name;
  job.engine = engine;
  job.parallel_runs = 2;
  job.packing_seeds = std::move(seeds);
  job.run_dir = std::filesystem::temp_directory_path() / ("graincal_unit_" + name);
  TestCase t;
  t.name = "d40";
  t.scenario = load_scenario_file(std::string(GRAINCAL_TEST_DATA) + "/ci_scale/scenario.toml");
  job.tests = {t};
  job.free = {{"shear_modulus_pa", {"particle.shear_modulus_pa"}, 2e6, 60e6, 11e6, Scale::log},
              {"static_friction", {"particle_particle.static_friction"}, 0.1, 1.0, 0.6, Scale::linear}};
  return job;
}

std::vector<diagnosis::FeatureStats> planted_effect_shift(const CalibrationJob& job, const std::string& effect, double value) {
  using namespace diagnosis;
  const auto engine = make_engine(job.engine, 1, job.run_dir);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs);
  const EngineDiagnosisModel model(job, evaluator);
  if (!model.implements(effect)) throw std::runtime_error(job.engine + " does not implement " + effect);
  ParamValues values{{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}};
  const TestSet without = model.predict(values, {});
  values[find_effect(effect).parameters.front().name] = value;
  const TestSet with = model.predict(values, {effect});
  if (model.failed_predictions() != 0) throw std::runtime_error("a prediction failed");
  // Residuals with - without against the seed scatter of both.
  const WhereAnalysis where = locate_gap(compute_residuals(with, without, SegmentSettings{}), SegmentSettings{});
  for (const auto& f : where.pooled)
    std::cout << fmt::format("[ measured ] {:<24} mean z {:+.2f}  rms z {:.2f}\n", f.feature, f.z_mean, f.z_rms);
  return where.pooled;
}

const diagnosis::FeatureStats& feature_of(const std::vector<diagnosis::FeatureStats>& pooled, const std::string& feature) {
  const auto it = std::find_if(pooled.begin(), pooled.end(),
                               [&](const diagnosis::FeatureStats& f) { return f.feature == feature; });
  if (it == pooled.end()) throw std::runtime_error("no feature " + feature);
  return *it;
}

}  // namespace graincal::test_support
