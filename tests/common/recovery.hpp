#pragma once
// Parameter recovery on LIGGGHTS, shared by the CI-scale test (tests/unit) and the full-size
// one (tests/long): synthetic labelled "lab" curves at a known truth, then `calibrate`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <sstream>

#include "core/text_file.hpp"
#include "evaluate/engines.hpp"
#include "report/calibration_report.hpp"
#include "analysis/synthetic.hpp"
#include "io/config.hpp"
#include "io/instron.hpp"

namespace graincal::recovery_test {
namespace fs = std::filesystem;

struct Recovery {
  CalibrationResult result;
  CalibrationJob job;
};

// Writes one synthetic, labelled truth curve per truth seed (a lab's replicate fills) next to
// a copy of the job, whose [[test]] becomes one test per curve, then fits. fresh: start from
// an empty folder (no cached simulations), as CI does.
inline Recovery recover(const std::string& job_template, const std::string& scenario_file,
                        const std::vector<std::uint32_t>& truth_seeds, double g_truth, double mu_truth,
                        const std::string& name, bool fresh = false) {
  const fs::path dir = fs::temp_directory_path() / ("graincal-recovery-" + name);
  if (fresh) fs::remove_all(dir);
  fs::create_directories(dir);
  const auto engine = make_engine("liggghts", 1, dir);
  ProgressBoard board(std::cerr, 30);
  Evaluator truth_eval(*engine, dir / "truth", 2, &board);
  std::vector<Scenario> truths;
  for (std::uint32_t seed : truth_seeds) {
    Scenario truth = load_scenario_file(scenario_file);
    truth.material.particle.shear_modulus_pa = g_truth;
    truth.material.particle_particle.static_friction = mu_truth;
    truth.packing_seed = seed;
    truths.push_back(truth);
  }
  const auto outcomes = truth_eval.run_all(truths);
  std::string tests;
  for (std::size_t k = 0; k < truths.size(); ++k) {
    EXPECT_TRUE(outcomes[k].result);
    if (!outcomes[k].result) continue;
    const std::uint32_t seed = truth_seeds[k];
    const Curve noisy = add_instron_noise(laboratory_curve(*outcomes[k].result, truths[k]), InstronNoise{}, 7 + seed);
    const std::string csv = "truth_" + std::to_string(seed) + ".csv";
    write_instron_csv(dir / csv, noisy,
                      {{"Synthetic", "yes"},
                       {"Command", "tests/long/test_recovery_liggghts.cpp (" + name + ")"},
                       {"Parameters", "G=" + std::to_string(g_truth) + " mu_s=" + std::to_string(mu_truth) +
                                          " seed=" + std::to_string(seed) + " noise seed=" + std::to_string(7 + seed)}});
    tests += "[[test]]\nname = \"seed" + std::to_string(seed) + "\"\nmeasurement = \"" + csv + "\"\n\n";
  }
  std::string text = read_text_file(job_template);
  text = std::regex_replace(text, std::regex("material = \"[^\"]*\""),
                            "material = \"" + std::string(GRAINCAL_SOURCE_DIR) + "/data/materials/sunflower.toml\"");
  text = std::regex_replace(text, std::regex("\\[\\[test\\]\\]\nname = \"[^\"]*\"\nmeasurement = \"[^\"]*\"\n\n?"), tests);
  text = std::regex_replace(text, std::regex("run_dir = \"[^\"]*\"\n"), "");
  std::ofstream(dir / "job.toml") << text;
  Recovery r;
  r.job = load_job_file(dir / "job.toml");
  r.job.run_dir = dir / "fit";
  Evaluator evaluator(*engine, r.job.run_dir, 2, &board);
  r.result = calibrate(r.job, evaluator, board);
  write_calibration_outputs(r.job, r.result, dir / "result");
  for (const auto& p : r.result.parameters)
    std::cout << "[ measured ] " << name << " " << p.name << " = " << p.value << " 95% [" << p.lower_95 << ", "
              << p.upper_95 << "]" << (p.identifiable ? "" : " NOT PINNED: " + p.reason) << "\n";
  std::cout << "[ measured ] " << name << " evaluations " << r.result.history.size() << ", simulations "
            << r.result.simulations_run << ", wall " << r.result.wall_time_s << " s\n";
  return r;
}


}  // namespace graincal::recovery_test
