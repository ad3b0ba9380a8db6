// The decisive-test stage on the analytic fake: which models tie, what each extra test
// predicts for them, and the suggestion in words.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "diagnosis/decisive.hpp"
#include "diagnosis/diagnosis.hpp"
#include "diagnosis/selfcheck.hpp"
#include "report/diagnosis_report.hpp"
#include "support/fake_oedometer.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

Contender contender(const std::string& label, std::vector<std::string> effects, ParamValues values, double delta_aicc) {
  return Contender{label, std::move(effects), std::move(values), delta_aicc};
}

// A fitted candidate, supported as the information stage decides (AICc lower by more than 2)
// unless `lost_support` (to the packing lottery or the held-out data).
Candidate fitted(const std::string& label, double delta_aicc, bool lost_support = false) {
  Candidate c;
  c.label = label;
  c.effects = {label};
  c.fitted = true;
  c.delta_aicc = delta_aicc;
  c.supported = delta_aicc < -SupportSettings{}.min_aicc_improvement && !lost_support;
  c.beats_lottery = !lost_support;
  return c;
}

const ExtraTestPrediction& prediction(const DecisiveTest& d, const std::string& test) {
  for (const auto& p : d.predictions)
    if (p.test == test) return p;
  throw std::runtime_error("no prediction for " + test);
}

// Measured curves without the base load cell and the wall pressure cell (a plain lab).
TestSet piston_only(TestSet t) {
  for (auto& test : t) {
    test.observables.erase(observable::base_piston_ratio);
    test.observables.erase(observable::lateral_stress_ratio);
  }
  return t;
}

}  // namespace

TEST(DecisiveTest, TheTwoBestModelsTieWithinTwoOfAICcAndOneThatLostItsSupportIsNoContender) {
  const DiagnosisSettings settings;
  DiagnosisResult d;
  d.baseline.values = FakeOedometer::reference_truth();
  d.candidates = {fitted("contact_plasticity", -10.0), fitted("wall_friction", -8.5), fitted("particle_shape", -3)};
  auto pair = equally_explaining(d, settings);
  ASSERT_TRUE(pair.has_value());
  EXPECT_EQ(pair->first.label, "contact_plasticity");
  EXPECT_EQ(pair->second.label, "wall_friction");

  d.candidates = {fitted("contact_plasticity", -10.0), fitted("wall_friction", -7.9)};
  EXPECT_FALSE(equally_explaining(d, settings).has_value());  // 2.1 apart: the first is better

  // A candidate that adds nothing (its AICc pays for its parameter) ties with the baseline.
  d.candidates = {fitted("machine_compliance", 1.7)};
  pair = equally_explaining(d, settings);
  ASSERT_TRUE(pair.has_value());
  EXPECT_EQ(pair->first.label, "baseline");
  EXPECT_EQ(pair->second.label, "machine_compliance");

  // A lottery loser is matched by a new packing alone, and one the held-out data veto
  // predicts what it was not fitted to worse than the baseline: neither models the data.
  d.candidates = {fitted("polydispersity", -12.0, true), fitted("wall_friction", -3.0)};
  EXPECT_FALSE(equally_explaining(d, settings).has_value());
}

TEST(DecisiveTest, ABlankRunReadsTheFrameComplianceTimesTheForceAboveThePreload) {
  const FakeOedometer model({FakeOedometer::default_tests().front()});
  const ParamValues truth = FakeOedometer::reference_truth();
  ParamValues with_frame = truth;
  const double compliance_m_per_n = 4e-7;
  with_frame["compliance"] = compliance_m_per_n;
  const TestSet measured = piston_only(synthetic_measurement(model, with_frame, {"machine_compliance"}, 5));
  const DecisiveTest d = decisive_test(model, measured, contender("baseline", {}, truth, 0.0),
                                       contender("machine_compliance", {"machine_compliance"}, with_frame, 0.5),
                                       DiagnosisSettings{});
  const ExtraTestPrediction& blank = prediction(d, "blank test");
  ASSERT_TRUE(blank.not_available.empty()) << blank.not_available;
  // The recorded travel is d + C (F - F0) (machine_compliance.cpp); with no grains d = 0, so
  // the blank run reads C (F_max - F0) = 4e-7 m/N x 685 N = 0.274 mm. 1e-15 m: rounding.
  const FakeTestSpec spec = FakeOedometer::default_tests().front();
  EXPECT_NEAR(blank.value_b, compliance_m_per_n * (spec.target_force_n - spec.preload_force_n), 1e-15);
  EXPECT_EQ(blank.value_a, 0.0);
  // Its band: the piston curve's packing band at the peak (the fake's 0.5 % of the peak
  // travel; the larger of the two models'), which the subtracted travel must exceed.
  const TestSet with = predict_with_effects(model, with_frame, {"machine_compliance"});
  EXPECT_NEAR(blank.band, with[0].loading.scatter_m.back(), 1e-15);
  EXPECT_NEAR(blank.separation, blank.value_b / blank.band, 1e-9);
  // The same parameters otherwise: the instruments read the same for both models.
  EXPECT_EQ(prediction(d, "base load cell").separation, 0.0);
  EXPECT_EQ(prediction(d, "wall pressure cell").separation, 0.0);
  // The suggestion is the most separating test: here the second diameter, whose four times
  // the force puts four times the frame travel on a bed of the same height.
  ASSERT_TRUE(d.best.has_value());
  for (const auto& p : d.predictions) EXPECT_LE(p.separation, d.predictions[*d.best].separation) << p.test;
  EXPECT_EQ(d.predictions[*d.best].test, "second diameter (2x)");
  // Without the variants, the blank run (0.274 mm against a band of a few hundredths), with
  // both readings in the text.
  DiagnosisSettings piston_and_blank_only;
  piston_and_blank_only.decisive.simulate_variants = false;
  const DecisiveTest e = decisive_test(model, measured, contender("baseline", {}, truth, 0.0),
                                       contender("machine_compliance", {"machine_compliance"}, with_frame, 0.5),
                                       piston_and_blank_only);
  ASSERT_TRUE(e.best.has_value());
  EXPECT_EQ(e.predictions[*e.best].test, "blank test");
  EXPECT_NE(e.text.find("baseline and machine_compliance explain the data equally (AICc 0.5 apart); a blank test "
                        "would decide: it reads frame travel at the peak force 0.000 mm for baseline against 0.274 mm "
                        "for machine_compliance"),
            std::string::npos)
      << e.text;
}

// Only a blank test already subtracted makes the blank run "already run"; compliance that is no
// candidate for another reason (withheld by the self-check) leaves it to be predicted.
TEST(DecisiveTest, ABlankRunIsAlreadyRunOnlyWhereTheDataAreCorrectedForTheFrame) {
  const FakeOedometer model({FakeOedometer::default_tests().front()});
  const ParamValues truth = FakeOedometer::reference_truth();
  const TestSet measured = piston_only(synthetic_measurement(model, truth, {}, 5));
  ParamValues with_wall = truth;
  with_wall["wall_friction_ratio"] = 0.8;
  const auto blank_with = [&](const DiagnosisSettings& settings) {
    return prediction(decisive_test(model, measured, contender("baseline", {}, truth, 0.0),
                                    contender("wall_friction", {"wall_friction"}, with_wall, 0.5), settings),
                      "blank test");
  };
  DiagnosisSettings withheld;
  withheld.decisive.simulate_variants = false;
  withheld.candidates.not_candidates["machine_compliance"] = "withheld by the self-check";
  const ExtraTestPrediction predicted = blank_with(withheld);
  EXPECT_TRUE(predicted.not_available.empty()) << predicted.not_available;
  EXPECT_EQ(predicted.separation, 0.0);  // neither model has a frame: both read no travel
  DiagnosisSettings corrected = withheld;
  corrected.candidates.corrected.insert("machine_compliance");
  EXPECT_EQ(blank_with(corrected).not_available, "already run: every test's frame travel is subtracted");
}

TEST(DecisiveTest, InstrumentsAlreadyOnTheCylinderAreNotSuggestedAndTheOthersArePredicted) {
  const FakeOedometer model({FakeOedometer::default_tests().front()});
  const ParamValues truth = FakeOedometer::reference_truth();
  ParamValues weak_wall = truth;
  weak_wall["wall_friction_ratio"] = 0.4;
  TestSet measured = synthetic_measurement(model, truth, {}, 7);
  measured[0].observables.erase(observable::lateral_stress_ratio);  // a base load cell, no wall cell
  const DecisiveTest d = decisive_test(model, measured, contender("baseline", {}, truth, 0.0),
                                       contender("wall_friction", {"wall_friction"}, weak_wall, -0.3), DiagnosisSettings{});
  EXPECT_EQ(prediction(d, "base load cell").not_available, "already measured");
  const ExtraTestPrediction& wall = prediction(d, "wall pressure cell");
  ASSERT_TRUE(wall.not_available.empty());
  const TestSet a = model.predict(truth, {});
  const TestSet b = model.predict(weak_wall, {"wall_friction"});
  EXPECT_EQ(wall.value_a, a[0].observables.at(observable::lateral_stress_ratio));
  EXPECT_EQ(wall.value_b, b[0].observables.at(observable::lateral_stress_ratio));
  // No frame effect in either model: the blank run reads nothing for both.
  EXPECT_EQ(prediction(d, "blank test").value_a, 0.0);
  EXPECT_EQ(prediction(d, "blank test").value_b, 0.0);
  // Both variants were predicted on the fake's scaled specs.
  EXPECT_TRUE(prediction(d, "second diameter (2x)").not_available.empty());
  EXPECT_TRUE(prediction(d, "second bed height (half)").not_available.empty());
}

TEST(DecisiveTest, TwoModelsThatPredictTheSameAreSeparatedByNoTest) {
  const FakeOedometer model({FakeOedometer::default_tests().front()});
  const ParamValues truth = FakeOedometer::reference_truth();
  ParamValues no_frame = truth;
  no_frame["compliance"] = 0.0;
  const TestSet measured = piston_only(synthetic_measurement(model, truth, {}, 9));
  const DecisiveTest d = decisive_test(model, measured, contender("baseline", {}, truth, 0.0),
                                       contender("machine_compliance", {"machine_compliance"}, no_frame, 2.0),
                                       DiagnosisSettings{});
  EXPECT_FALSE(d.best.has_value());
  for (const auto& p : d.predictions) EXPECT_EQ(p.separation, 0.0) << p.test;
  EXPECT_NE(d.text.find("; no extra test the tool can simulate separates them by 2 noise bands (the closest, a blank "
                        "test, by 0.0)"),
            std::string::npos)
      << d.text;
}

// A model that cannot simulate variants: the suggestion comes from what it can predict.
TEST(DecisiveTest, AModelWithoutVariantsSaysWhyNotAndAVariantThatFailsIsReported) {
  struct NoVariants final : DiagnosisModel {
    FakeOedometer inner{{FakeOedometer::default_tests().front()}};
    std::string name() const override { return "no-variants"; }
    std::vector<ParamSpec> baseline_parameters() const override { return inner.baseline_parameters(); }
    ParamValues nominal() const override { return inner.nominal(); }
    bool implements(const std::string& e) const override { return inner.implements(e); }
    TestSet predict(const ParamValues& v, const std::vector<std::string>& e) const override { return inner.predict(v, e); }
    std::vector<TestVariant> test_variants() const override { return {{"second diameter (2x)", 2.0, 1.0}}; }
  } model;
  const ParamValues truth = FakeOedometer::reference_truth();
  const TestSet measured = piston_only(synthetic_measurement(model.inner, truth, {}, 3));
  const DecisiveTest d = decisive_test(model, measured, contender("baseline", {}, truth, 0.0),
                                       contender("baseline again", {}, truth, 0.0), DiagnosisSettings{});
  EXPECT_EQ(prediction(d, "second diameter (2x)").not_available,
            "model 'no-variants' cannot predict the variant test 'second diameter (2x)'");
  DiagnosisSettings off;
  off.decisive.simulate_variants = false;
  const DecisiveTest without = decisive_test(model, measured, contender("baseline", {}, truth, 0.0),
                                             contender("baseline again", {}, truth, 0.0), off);
  EXPECT_EQ(without.predictions.size(), 3u);  // blank test, base load cell, wall pressure cell
}

// The whole diagnosis: on one test, plasticity and a denser fill fit the piston curve equally
// well (the fake's two effects trade against friction there); the stage names the extra test
// that separates them, and once the lab has run that test the diagnosis finds the planted effect.
TEST(DecisiveTest, TheSuggestedTestOnceRunBreaksTheTieInFavourOfThePlantedEffect) {
  const FakeOedometer model({FakeOedometer::default_tests().front()});
  ParamValues truth = FakeOedometer::reference_truth();
  truth["plasticity_ratio"] = 0.35;
  const TestSet lab = synthetic_measurement(model, truth, {"contact_plasticity"}, 3);
  const TestSet measured = piston_only(lab);
  DiagnosisSettings settings;
  settings.holdout.mode = HoldoutMode::none;  // one test: judged by AICc alone
  const DiagnosisResult d = diagnose(model, measured, model.nominal(), settings);
  ASSERT_TRUE(d.decisive.has_value()) << d.verdict;
  const DecisiveTest& t = *d.decisive;
  const std::vector<std::string> pair{t.a.label, t.b.label};
  EXPECT_NE(std::find(pair.begin(), pair.end(), "contact_plasticity"), pair.end()) << t.text;
  ASSERT_TRUE(t.best.has_value()) << t.text;
  const ExtraTestPrediction& p = t.predictions[*t.best];
  EXPECT_GE(p.separation, settings.decisive.min_separation);
  // The report's section and its JSON block.
  EXPECT_NE(report_markdown(d, {}, {}).find("## Which test would decide\n\n" + t.text), std::string::npos);
  const auto j = to_json(d);
  EXPECT_EQ(j.at("decisive_test").at("decides"), p.test);
  EXPECT_EQ(j.at("decisive_test").at("predictions").size(), t.predictions.size());

  // The lab runs it: its reading (the synthetic lab's, with its noise) joins the data.
  ASSERT_TRUE(lab[0].observables.count(p.reading)) << p.reading;
  TestSet with_reading = measured;
  with_reading[0].observables[p.reading] = lab[0].observables.at(p.reading);
  const DiagnosisResult again = diagnose(model, with_reading, model.nominal(), settings);
  ASSERT_NE(again.best_candidate(), nullptr) << again.verdict;
  EXPECT_EQ(again.best_candidate()->label, "contact_plasticity") << again.verdict;
  EXPECT_FALSE(again.decisive && (again.decisive->a.label == "contact_plasticity" ||
                                  again.decisive->b.label == "contact_plasticity"))
      << again.decisive->text;
}
