// The fast approach (numerics.approach_speedup): the piston closes the gap to the bed at a
// higher speed until its first contact force, then preloads as before. On LIGGGHTS at CI
// scale (the 40 mm oedometer of tests/data/ci_scale, four packings) it must take fewer steps
// and leave the measured curve (zeroed at the preload) within the packing noise.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include <fmt/format.h>

#include "analysis/synthetic.hpp"
#include "evaluate/engines.hpp"
#include "evaluate/evaluator.hpp"
#include "io/config.hpp"
#include "liggghts/deck_writer.hpp"
#include "numerics/statistics.hpp"

using namespace graincal;

namespace {

struct RunFeatures {
  double peak_travel_m = 0;     // piston travel from the preload to the target force
  double residual_m = 0;        // travel left at the end of unloading
  double steps = 0;
};

RunFeatures features(const SimulationResult& r, const Scenario& s) {
  // Zeroed at the preload, as the fit sees the curve.
  const Branches b = split_branches(laboratory_curve(r, s), s.protocol.preload_force_n);
  RunFeatures f;
  f.peak_travel_m = b.peak_displacement_m;
  f.residual_m = b.unloading.displacement_m.back();
  f.steps = r.steps;
  return f;
}

}  // namespace

TEST(FastApproach, TheDeckApproachesFastThenPreloadsAtThePreloadSpeed) {
  Scenario s = load_scenario_file(std::string(GRAINCAL_TEST_DATA) + "/ci_scale/scenario.toml");
  Packing packing;
  packing.spheres.push_back({0, 0, 0.004, 0.004, 759, 0});
  const std::string plain = liggghts::write_compression_deck(s, packing).at(liggghts::kDeckName);
  EXPECT_EQ(plain.find("approach"), std::string::npos);
  s.numerics.approach_speedup = 10;
  const std::string fast = liggghts::write_compression_deck(s, packing).at(liggghts::kDeckName);
  const double v_preload = s.protocol.preload_speed_m_s * s.numerics.preload_speedup;
  const auto approach = fast.find(fmt::format("linear 0.0 0.0 {}\n", liggghts::number(-10 * v_preload, "v")));
  const auto preload = fast.find(fmt::format("linear 0.0 0.0 {}\n", liggghts::number(-v_preload, "v")));
  ASSERT_NE(approach, std::string::npos);
  ASSERT_NE(preload, std::string::npos);
  EXPECT_LT(approach, preload);
  EXPECT_NE(fast.find("if \"${fp} > 0\" then \"jump SELF approach_done\""), std::string::npos);
}

TEST(FastApproach, FewerStepsAndTheCurveWithinThePackingNoise) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "graincal_unit_fast_approach";
  const auto engine = make_engine("liggghts", 1, dir);
  Evaluator evaluator(*engine, dir, 2);
  const Scenario base = load_scenario_file(std::string(GRAINCAL_TEST_DATA) + "/ci_scale/scenario.toml");
  std::vector<Scenario> runs;
  for (std::uint32_t seed = 1; seed <= 4; ++seed)
    for (double speedup : {0.0, 10.0}) {
      Scenario s = base;
      s.packing_seed = seed;
      s.numerics.approach_speedup = speedup;
      runs.push_back(s);
    }
  const auto outcomes = evaluator.run_all(runs);
  std::vector<double> peak_plain, residual_plain, peak_change, residual_change;
  double steps_plain = 0, steps_fast = 0;
  for (std::size_t k = 0; k < runs.size(); k += 2) {
    ASSERT_TRUE(outcomes[k].result && outcomes[k + 1].result);
    const RunFeatures plain = features(*outcomes[k].result, runs[k]);
    const RunFeatures fast = features(*outcomes[k + 1].result, runs[k + 1]);
    peak_plain.push_back(plain.peak_travel_m);
    residual_plain.push_back(plain.residual_m);
    peak_change.push_back(fast.peak_travel_m - plain.peak_travel_m);
    residual_change.push_back(fast.residual_m - plain.residual_m);
    steps_plain += plain.steps;
    steps_fast += fast.steps;
    std::cout << fmt::format("[ measured ] seed {}: steps {:.0f} -> {:.0f}, peak travel {:.4f} -> {:.4f} mm, residual {:.4f} -> {:.4f} mm\n",
                             runs[k].packing_seed, plain.steps, fast.steps, 1e3 * plain.peak_travel_m,
                             1e3 * fast.peak_travel_m, 1e3 * plain.residual_m, 1e3 * fast.residual_m);
  }
  const double peak_band = mean_and_deviation(peak_plain).standard_deviation;
  const double residual_band = mean_and_deviation(residual_plain).standard_deviation;
  const double peak_shift = mean_and_deviation(peak_change).mean;
  const double residual_shift = mean_and_deviation(residual_change).mean;
  std::cout << fmt::format("[ measured ] steps {:.0f} -> {:.0f} ({:.2f}x); peak shift {:+.4f} mm (band {:.4f}); residual shift "
                           "{:+.4f} mm (band {:.4f})\n",
                           steps_plain, steps_fast, steps_plain / steps_fast, 1e3 * peak_shift, 1e3 * peak_band,
                           1e3 * residual_shift, 1e3 * residual_band);
  EXPECT_LT(steps_fast, steps_plain);
  EXPECT_LT(std::abs(peak_shift), peak_band);
  EXPECT_LT(std::abs(residual_shift), residual_band);
}
