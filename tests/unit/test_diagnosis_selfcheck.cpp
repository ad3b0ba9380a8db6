// The self-check on the analytic fake: each registered effect planted in turn, plus a null
// case. This is the end-to-end test of where / which / how far.
#include <gtest/gtest.h>

#include <iostream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "diagnosis/selfcheck.hpp"
#include "support/fake_oedometer.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

TEST(DiagnosisSelfCheck, FakeRanksEveryPlantedEffectFirstAndFlagsNothingInTheNullCase) {
  const FakeOedometer model(FakeOedometer::default_tests());
  SelfCheckSettings settings;
  settings.truth = FakeOedometer::reference_truth();
  const SelfCheckResult r = run_self_check(model, settings);
  std::cout << r.confusion_table() << "\n" << r.summary_table();
  ASSERT_EQ(r.cases.size(), 7u);  // null + six registered effects, all supported by the fake
  EXPECT_EQ(r.cases.front().planted, "none");
  for (const auto& c : r.cases) {
    EXPECT_TRUE(c.correct) << c.planted << " diagnosed as " << c.diagnosed << ": " << c.verdict;
    if (c.planted == "none") {
      EXPECT_NE(c.verdict.find("no structured gap beyond packing noise"), std::string::npos);
      continue;
    }
    EXPECT_TRUE(c.recovered) << c.planted << ": " << c.fitted_value << " +/- " << c.sigma << " vs " << c.true_value;
    // Planted gaps are 4 to 70 noise bands; once explained, what is left is the band itself,
    // so at least 70 % of the RMS gap must go (the pair threshold of the diagnosis).
    EXPECT_GE(c.gap_reduction, 0.7) << c.planted;
    EXPECT_GT(c.heldout_reduction, 0.5) << c.planted;
    // The truth scores near the band (the noise the data were given), far below the baseline,
    // and the planted refit, a least-squares optimum on the same data, at or below the truth
    // (1 % for BOBYQA's stopping tolerance on this smooth fake).
    EXPECT_GT(c.truth_reduction, 0.7) << c.planted;
    EXPECT_LT(c.planted_fit_objective, 1.01 * c.truth_objective) << c.planted;
  }
  // The confusion table is the identity: one planted case per row, on the diagonal.
  const std::string table = r.confusion_table();
  for (std::size_t i = 0; i < r.cases.size(); ++i) {
    std::string row = fmt::format("| {} |", r.cases[i].planted);
    for (std::size_t j = 0; j < r.cases.size(); ++j) row += i == j ? " 1 |" : " 0 |";
    EXPECT_NE(table.find(row), std::string::npos) << row << "\n" << table;
  }
}

TEST(DiagnosisSelfCheck, ACaseKeepsItsNoiseSeedWhateverRunsWithIt) {
  // By place in the registry: plasticity, wall friction, shape, polydispersity, compliance,
  // packing density. With every effect planted in registry order this equals base + case index.
  EXPECT_EQ(case_noise_seed(7, "none"), 7u);
  EXPECT_EQ(case_noise_seed(7, "contact_plasticity"), 8u);
  EXPECT_EQ(case_noise_seed(7, "wall_friction"), 9u);
  EXPECT_EQ(case_noise_seed(7, "machine_compliance"), 12u);
  const FakeOedometer model(FakeOedometer::default_tests());
  const auto cases = planted_cases(model, {}, true);
  for (std::size_t i = 0; i < cases.size(); ++i) EXPECT_EQ(case_noise_seed(7, cases[i]), 7u + i) << cases[i];
}

TEST(DiagnosisSelfCheck, AFlaggedGapThatNoCandidateExplainsIsNotANullVerdict) {
  // The null case: "nothing may be flagged". A structured gap with no explaining
  // candidate is labelled as such and fails the null case (it used to read "none": correct).
  DiagnosisResult d;
  SelfCheckCase null_case;
  null_case.planted = "none";
  d.before.structured_gap = false;
  score_case(null_case, d, nullptr);
  EXPECT_EQ(null_case.diagnosed, "none");
  EXPECT_TRUE(null_case.correct);
  d.before.structured_gap = true;
  score_case(null_case, d, nullptr);
  EXPECT_EQ(null_case.diagnosed, "unexplained gap");
  EXPECT_FALSE(null_case.correct);
  SelfCheckResult r;
  r.cases = {null_case};
  EXPECT_NE(r.confusion_table().find("| none | unexplained gap |\n|---|---|---|\n| none | 0 | 1 |"),
            std::string::npos)
      << r.confusion_table();
}

TEST(DiagnosisSelfCheck, ALogScaleParameterIsJudgedOnItsLogRange) {
  ParamSpec ratio;
  ratio.name = "wall_friction_ratio";
  ratio.lower = 0.25;
  ratio.upper = 4;
  ratio.log_scale = true;
  // The LIGGGHTS wall-friction case: 0.324 +- 0.032 against 0.45. |ln(0.324 / 0.45)| = 0.33,
  // above both 2 sigma / value = 0.20 and 5 % of ln 16 = 0.139; on the linear range it passed
  // (|0.126| <= 0.05 * 3.75 = 0.1875).
  EXPECT_FALSE(parameter_recovered(ratio, 0.324, 0.032, 0.45));
  EXPECT_TRUE(parameter_recovered(ratio, 0.43, 0.01, 0.45));  // ln 0.956 = -0.045
  ratio.log_scale = false;
  EXPECT_TRUE(parameter_recovered(ratio, 0.324, 0.032, 0.45));
  ParamSpec lambda;  // linear: 0.362 +- 0.012 against 0.35 is within 2 sigma
  lambda.lower = 0;
  lambda.upper = 0.7;
  EXPECT_TRUE(parameter_recovered(lambda, 0.362, 0.012, 0.35));
  EXPECT_FALSE(parameter_recovered(lambda, 0.45, 0.012, 0.35));  // 0.1 > max(0.024, 0.035)
}

// Leave one effect out: each effect planted and withheld from the candidates. The verdict
// must be an unexplained gap (the closest candidate named only as a partial explanation, with
// the share it closes), never another effect as the full explanation.
TEST(DiagnosisSelfCheck, AWithheldEffectLeavesAnUnexplainedGapNeverAnotherEffectAsTheFullExplanation) {
  const FakeOedometer model(FakeOedometer::default_tests());
  SelfCheckSettings settings;
  settings.truth = FakeOedometer::reference_truth();
  settings.include_null = false;
  settings.effects = {"wall_friction"};  // one ordinary case beside the withheld ones
  settings.withheld = {"contact_plasticity", "wall_friction", "particle_shape", "polydispersity", "machine_compliance",
                       "packing_density"};
  const SelfCheckResult r = run_self_check(model, settings);
  std::cout << r.confusion_table() << "\n" << r.summary_table();
  ASSERT_EQ(r.cases.size(), 7u);
  EXPECT_FALSE(r.cases.front().withheld);
  EXPECT_TRUE(r.cases.front().correct) << r.cases.front().verdict;
  for (std::size_t i = 1; i < r.cases.size(); ++i) {
    const SelfCheckCase& c = r.cases[i];
    EXPECT_TRUE(c.withheld);
    EXPECT_TRUE(c.correct) << c.planted << " withheld, diagnosed as " << c.diagnosed << ": " << c.verdict;
    if (c.partial)  // the stand-in is named as part of it, with where the rest lies
      EXPECT_NE(c.verdict.find(c.diagnosed + " explains part of it"), std::string::npos) << c.verdict;
    else
      EXPECT_NE(c.verdict.find("no candidate effect explains it"), std::string::npos) << c.verdict;
  }
}

TEST(DiagnosisSelfCheck, WithheldCasesRunAloneUnlessOrdinaryOnesAreNamed) {
  const FakeOedometer model(FakeOedometer::default_tests());
  const auto labels = [](const std::vector<PlannedCase>& plan) {
    std::vector<std::string> out;
    for (const auto& c : plan) out.push_back(case_label(c.planted, c.withheld));
    return out;
  };
  EXPECT_EQ(labels(self_check_plan(model, {}, true, {"wall_friction"})),
            (std::vector<std::string>{"none", "wall_friction withheld"}));
  EXPECT_EQ(labels(self_check_plan(model, {"contact_plasticity"}, false, {"wall_friction"})),
            (std::vector<std::string>{"contact_plasticity", "wall_friction withheld"}));
  EXPECT_EQ(self_check_plan(model, {}, true, {}).size(), 7u);  // null + the fake's six effects
  const auto error = [&](const std::vector<std::string>& withheld) {
    try {
      self_check_plan(model, {}, false, withheld);
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error({"none"}), "self-check: 'none' cannot be withheld (it plants nothing)");
  EXPECT_EQ(error({"gravity"}), "unknown effect 'gravity'");
  // The withheld effect is no candidate of its case, with the reason the report gives.
  const DiagnosisSettings s = case_settings(DiagnosisSettings{}, {"wall_friction", true});
  EXPECT_EQ(s.candidates.not_candidates.at("wall_friction"),
            "withheld by the self-check (leave one effect out: it is planted in the lab)");
  EXPECT_TRUE(case_settings(DiagnosisSettings{}, {"wall_friction", false}).candidates.not_candidates.empty());
}
