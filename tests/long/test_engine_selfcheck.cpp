// The diagnosis self-check on real engines (ctest -L long; hours on LIGGGHTS). Each case
// plants one effect at its example value in synthetic Instron data of the CI-scale
// oedometer, diagnoses with it withheld and must name it; the null case must stay null.
// GRAINCAL_SELFCHECK_EFFECTS=a,b limits the cases; GRAINCAL_SELFCHECK_EVALUATIONS sets the
// per-fit budget (default 8).
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "analysis/engine_diagnosis.hpp"
#include "evaluate/engines.hpp"
#include "io/config.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

CalibrationJob ci_job(const std::string& engine) {
  CalibrationJob job;
  job.name = "selfcheck-" + engine;
  job.engine = engine;
  job.parallel_runs = 2;
  job.packing_seeds = {1, 2};
  job.run_dir = std::filesystem::temp_directory_path() / ("graincal_long_selfcheck_" + engine);
  TestCase t;
  t.name = "d40";
  t.scenario = load_scenario_file(std::string(GRAINCAL_TEST_DATA) + "/ci_scale/scenario.toml");
  job.tests = {t};
  job.free = {{"shear_modulus_pa", {"particle.shear_modulus_pa"}, 2e6, 60e6, 11e6, Scale::log},
              {"static_friction", {"particle_particle.static_friction"}, 0.1, 1.0, 0.6, Scale::linear}};
  return job;
}

void run(const std::string& engine_name) {
  const CalibrationJob job = ci_job(engine_name);
  const auto engine = make_engine(job.engine, 1, job.run_dir);
  ProgressBoard board(std::cerr);
  Evaluator evaluator(*engine, job.run_dir, job.parallel_runs, &board);
  EngineSelfCheckSettings s;
  const char* evals = std::getenv("GRAINCAL_SELFCHECK_EVALUATIONS");
  s.diagnosis = dem_diagnosis_settings(evals ? std::atoi(evals) : 8);
  if (const char* e = std::getenv("GRAINCAL_SELFCHECK_EFFECTS")) {
    std::stringstream list(e);
    for (std::string item; std::getline(list, item, ',');) s.effects.push_back(item);
  }
  s.command = "graincal_long_tests --gtest_filter=EngineSelfCheck." + engine_name;
  const auto r = run_engine_self_check(job, evaluator, {{"shear_modulus_pa", 11e6}, {"static_friction", 0.6}}, s,
                                       job.run_dir / "selfcheck");
  std::cout << r.confusion_table() << "\n" << r.summary_table() << "\n"
            << evaluator.simulations_run() << " simulations, " << evaluator.cache_hits() << " from cache\n";
  EXPECT_EQ(r.correct(), r.cases.size());
}

}  // namespace

TEST(EngineSelfCheck, native) { run("native"); }
TEST(EngineSelfCheck, liggghts) { run("liggghts"); }
