// A running diagnosis tells its observer every stage and every prediction it scores, and
// ProgressLines prints them: what `calib diagnose` shows while it runs.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "diagnosis/diagnosis.hpp"
#include "diagnosis/observer.hpp"
#include "diagnosis/progress_lines.hpp"
#include "diagnosis/selfcheck.hpp"
#include "support/fake_oedometer.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

struct Recorder final : DiagnosisObserver {
  std::vector<std::string> stages;
  std::vector<PredictionEvent> predictions;
  std::size_t fits = 0;
  void stage_started(const std::string& stage, std::size_t index, std::size_t count) override {
    stages.push_back(std::to_string(index) + "/" + std::to_string(count) + " " + stage);
  }
  void prediction_scored(const PredictionEvent& e) override { predictions.push_back(e); }
  void fit_finished(const FitEvent&) override { ++fits; }
};

}  // namespace

TEST(DiagnosisProgress, EveryStageAndEveryScoredPredictionIsReported) {
  const FakeOedometer fake(FakeOedometer::default_tests());
  ParamValues truth = FakeOedometer::reference_truth();
  truth["wall_friction_ratio"] = 0.45;
  const TestSet measured = synthetic_measurement(fake, truth, {"wall_friction"}, 3);
  Recorder recorder;
  DiagnosisSettings s;
  s.optimizer.max_evaluations = 30;
  s.holdout.mode = HoldoutMode::none;
  s.observer = &recorder;
  const DiagnosisResult d = diagnose(fake, measured, FakeOedometer::reference_truth(), s);
  ASSERT_FALSE(d.null_verdict());
  // All ten stages ran, in order, the baseline first, the decisive test after the verdict.
  ASSERT_EQ(recorder.stages.size(), 10u);
  EXPECT_EQ(recorder.stages.front(), "1/10 baseline");
  EXPECT_EQ(recorder.stages[1], "2/10 candidates");
  EXPECT_EQ(recorder.stages[8], "9/10 verdict");
  EXPECT_EQ(recorder.stages.back(), "10/10 which test would decide");
  // Each fit's predictions count up from 1 and carry the running best of that fit.
  ASSERT_FALSE(recorder.predictions.empty());
  EXPECT_EQ(recorder.predictions.front().fit, "baseline");
  double best = recorder.predictions.front().objective;
  for (std::size_t i = 1; i < recorder.predictions.size(); ++i) {
    const auto& e = recorder.predictions[i];
    if (e.fit != recorder.predictions[i - 1].fit) {
      EXPECT_EQ(e.index, 1u) << e.fit;
      best = e.objective;
    } else {
      EXPECT_EQ(e.index, recorder.predictions[i - 1].index + 1) << e.fit;
      best = std::min(best, e.objective);
    }
    EXPECT_DOUBLE_EQ(e.best_objective, best) << e.fit << " " << e.index;
  }
  // The candidates' fits: every fitted single candidate scored predictions under its name.
  for (const auto& c : d.candidates) {
    if (!c.fitted || c.effects.size() != 1) continue;
    EXPECT_TRUE(std::any_of(recorder.predictions.begin(), recorder.predictions.end(),
                            [&](const PredictionEvent& e) { return e.fit == c.label; }))
        << c.label;
  }
  EXPECT_GT(recorder.fits, 0u);
}

TEST(DiagnosisProgress, ProgressLinesPrintStagesAndPredictions) {
  std::vector<std::string> lines;
  ProgressLines progress([&](const std::string& line) { lines.push_back(line); });
  progress.stage_started("candidates", 2, 9);
  progress.prediction_scored({"wall_friction", 1, 12, 0.5, 0.5});
  progress.prediction_scored({"wall_friction", 2, 12, 0.25, 0.25});
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "diagnosis: stage 2 of 9: candidates");
  EXPECT_EQ(lines[1].rfind("diagnosis: wall_friction prediction 1 of ~12: objective 0.5 (best of this fit 0.5)", 0), 0u)
      << lines[1];
  EXPECT_EQ(lines[2].rfind("diagnosis: wall_friction prediction 2 of ~12: objective 0.25 (best of this fit 0.25)", 0), 0u)
      << lines[2];
}

TEST(DiagnosisProgress, PredictionLinesCarryTheDiagnosisTimeLeftOnceAFitHasFinished) {
  std::vector<std::string> lines;
  ProgressLines progress([&](const std::string& line) { lines.push_back(line); });
  progress.prediction_scored({"wall_friction", 1, 12, 0.5, 0.5});
  EXPECT_EQ(lines.back().find("in the diagnosis"), std::string::npos) << lines.back();  // no estimate yet
  Candidate c;
  c.label = "wall_friction";
  progress.fit_finished({&c, 1, 7, "wall_friction", 0.25, 42.0});
  progress.prediction_scored({"machine_compliance", 1, 12, 0.4, 0.4});
  EXPECT_NE(lines.back().find(", ~42 min in the diagnosis"), std::string::npos) << lines.back();
}
