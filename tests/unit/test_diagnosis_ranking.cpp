// The "which" step on the analytic fake: pairs, the branch hold-out, signature pruning.
#include <gtest/gtest.h>

#include <algorithm>
#include <iterator>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "report/diagnosis_report.hpp"
#include "diagnosis/selfcheck.hpp"
#include "diagnosis/effects/registry.hpp"
#include "support/fake_oedometer.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {
ParamValues with_examples(ParamValues v, const std::vector<std::string>& effects) {
  for (const auto& name : effects)
    for (const auto& p : find_effect(name).parameters) v[p.name] = p.example;
  return v;
}
}  // namespace

TEST(DiagnosisRanking, TwoPlantedEffectsAreFoundAsAPairWhenNoSingleClosesTheGap) {
  const FakeOedometer model(FakeOedometer::default_tests());
  const std::vector<std::string> planted{"contact_plasticity", "wall_friction"};
  const TestSet measured =
      synthetic_measurement(model, with_examples(FakeOedometer::reference_truth(), planted), planted, 11);
  const DiagnosisResult d = diagnose(model, measured, model.nominal());
  ASSERT_FALSE(d.null_verdict());
  const Candidate* best = d.best_candidate();
  ASSERT_NE(best, nullptr) << d.verdict;
  std::vector<std::string> found = best->effects;
  std::sort(found.begin(), found.end());
  EXPECT_EQ(found, (std::vector<std::string>{"contact_plasticity", "wall_friction"})) << d.verdict;
  // Pairs were tried because the best single left more than 30 % of the excess gap.
  double best_single = 0;
  for (const auto& c : d.candidates)
    if (c.fitted && c.effects.size() == 1) best_single = std::max(best_single, c.excess_reduction);
  EXPECT_LT(best_single, DiagnosisSettings{}.pairs.threshold);
  EXPECT_NE(d.verdict.find("together with"), std::string::npos) << d.verdict;
}

TEST(DiagnosisRanking, SingleTestUsesTheLoadingToUnloadingHoldout) {
  const FakeOedometer model({FakeOedometer::default_tests().front()});
  const TestSet measured = synthetic_measurement(
      model, with_examples(FakeOedometer::reference_truth(), {"machine_compliance"}), {"machine_compliance"}, 3);
  const DiagnosisResult d = diagnose(model, measured, model.nominal());
  ASSERT_NE(d.best_candidate(), nullptr) << d.verdict;
  EXPECT_EQ(d.best_candidate()->label, "machine_compliance");
  EXPECT_NE(d.holdout_description.find("fit the loading branch"), std::string::npos);
  // Fitted on loading alone, compliance trades off against G (both soften the loading
  // branch), so only part of the unloading gap is predicted (23 % on this seed). Asked:
  // a clear improvement on the branch the fit never saw, not a particular size.
  EXPECT_GT(d.best_candidate()->heldout_reduction, 0.1);
}

TEST(DiagnosisRanking, SignatureRulesOutEffectsThatCannotMoveTheFlaggedFeatures) {
  WhereAnalysis w;
  FeatureStats ratio;
  ratio.feature = observable::base_piston_ratio;
  ratio.is_curve = false;
  ratio.mean = -0.05;  // the model carries too little load to the base
  ratio.beyond_band = true;
  w.pooled.push_back(ratio);
  EXPECT_EQ(signature_mismatch(find_effect("wall_friction"), w), "");
  const std::string reason = signature_mismatch(find_effect("contact_plasticity"), w);
  EXPECT_NE(reason.find("touches none of the flagged features (base_piston_ratio)"), std::string::npos) << reason;

  // Model residual strain too high: plasticity only raises it (one-sided: lambda_p >= 0), so
  // it is ruled out; packing density is two-sided (a shift either way) and stays.
  FeatureStats residual;
  residual.feature = observable::residual_strain;
  residual.is_curve = false;
  residual.mean = +0.05;
  residual.beyond_band = true;
  WhereAnalysis w2;
  w2.pooled.push_back(residual);
  EXPECT_NE(signature_mismatch(find_effect("contact_plasticity"), w2).find("opposite"), std::string::npos);
  EXPECT_EQ(signature_mismatch(find_effect("packing_density"), w2), "");
}

TEST(DiagnosisRanking, RankingHoldsOverSeveralNoiseSeeds) {
  // Robustness beyond the one seed of the self-check: several noise realisations.
  const FakeOedometer model(FakeOedometer::default_tests());
  SelfCheckSettings settings;
  settings.truth = FakeOedometer::reference_truth();
  const int seeds = 2;  // noise draws of the synthetic data
  std::size_t correct = 0, total = 0;
  for (int s = 0; s < seeds; ++s) {
    settings.noise_seed = 100 + 17 * static_cast<unsigned>(s);
    const SelfCheckResult r = run_self_check(model, settings);
    if (s == 0) std::cout << r.confusion_table();
    correct += r.correct();
    total += r.cases.size();
    for (const auto& c : r.cases) EXPECT_TRUE(c.correct) << "seed " << settings.noise_seed << ": " << c.planted << " -> " << c.diagnosed;
  }
  std::cout << correct << " / " << total << " correct\n";
}

TEST(DiagnosisRanking, AGapNoRegisteredEffectCanMakeIsFlaggedButNotExplained) {
  // A bump in mid loading (+6 bands at 50 % of the force range, Gaussian over 15 %) and a
  // base/piston offset: no registered effect makes this shape.
  const FakeOedometer model(FakeOedometer::default_tests());
  TestSet measured = synthetic_measurement(model, FakeOedometer::reference_truth(), {}, 5);
  const TestSet clean = model.predict(FakeOedometer::reference_truth(), {});
  for (std::size_t t = 0; t < measured.size(); ++t) {
    auto& load = measured[t].loading;
    const double f0 = measured[t].zero_force_n, fmax = load.force_n.back();
    const double band = clean[t].loading.scatter_m.front();
    for (std::size_t i = 0; i < load.size(); ++i) {
      const double u = (load.force_n[i] - f0) / (fmax - f0);
      load.displacement_m[i] += 6 * band * std::exp(-0.5 * std::pow((u - 0.5) / 0.15, 2));
    }
  }
  const DiagnosisResult d = diagnose(model, measured, model.nominal());
  EXPECT_FALSE(d.null_verdict());
  EXPECT_EQ(d.best_candidate(), nullptr) << d.verdict;
  EXPECT_NE(d.verdict.find("no candidate effect explains it"), std::string::npos) << d.verdict;
  std::cout << d.verdict << "\n";
}

// With no candidate explaining, the verdict names the supported one that closes the most of
// the excess gap, whatever the AICc order (the candidates' order); none supported: says why.
TEST(DiagnosisRanking, AnUnexplainedGapNamesTheClosestSupportedCandidate) {
  std::vector<Candidate> ranked(3);
  ranked[0].label = "machine_compliance";  // AICc leader, 33 % of the excess
  ranked[0].supported = true;
  ranked[0].excess_reduction = 0.33;
  ranked[1].label = "polydispersity";  // closes more but lost the packing lottery
  ranked[1].excess_reduction = 0.93;
  ranked[2].label = "wall_friction";
  ranked[2].supported = true;
  ranked[2].excess_reduction = 0.49;
  EXPECT_EQ(unexplained_gap_verdict("the gap lies in the unloading branch", ranked),
            "the gap lies in the unloading branch; no candidate effect explains it (the closest, wall_friction, "
            "closes only 49 % of the gap beyond packing noise)");
  for (auto& c : ranked) c.supported = false;
  EXPECT_EQ(unexplained_gap_verdict("", ranked),
            "there is a structured gap; no candidate effect explains it (none lowers AICc without raising the "
            "held-out error or losing the packing lottery)");
}

TEST(DiagnosisRanking, HoldoutCanBeSwitchedOffForSlowEngines) {
  const FakeOedometer model(FakeOedometer::default_tests());
  const TestSet measured = synthetic_measurement(
      model, with_examples(FakeOedometer::reference_truth(), {"contact_plasticity"}), {"contact_plasticity"}, 9);
  DiagnosisSettings settings;
  settings.holdout.mode = HoldoutMode::none;
  const DiagnosisResult d = diagnose(model, measured, model.nominal(), settings);
  ASSERT_NE(d.best_candidate(), nullptr) << d.verdict;
  EXPECT_EQ(d.best_candidate()->label, "contact_plasticity");
  EXPECT_TRUE(std::isnan(d.best_candidate()->heldout_reduction));
  EXPECT_EQ(d.verdict.find("held-out"), std::string::npos) << d.verdict;
}

namespace {
// The fake behind another DiagnosisModel, for test models that record or add something.
class ForwardingOedometer : public DiagnosisModel {
 public:
  explicit ForwardingOedometer(const FakeOedometer& inner) : inner_(inner) {}
  std::string name() const override { return "forwarding"; }
  std::vector<ParamSpec> baseline_parameters() const override { return inner_.baseline_parameters(); }
  ParamValues nominal() const override { return inner_.nominal(); }
  bool implements(const std::string& e) const override { return inner_.implements(e); }
  TestSet predict(const ParamValues& v, const std::vector<std::string>& active) const override {
    return inner_.predict(v, active);
  }

 private:
  const FakeOedometer& inner_;
};

// Records the aspect ratio of every prediction with particle_shape active.
class RecordingOedometer final : public ForwardingOedometer {
 public:
  using ForwardingOedometer::ForwardingOedometer;
  TestSet predict(const ParamValues& v, const std::vector<std::string>& active) const override {
    if (std::find(active.begin(), active.end(), "particle_shape") != active.end())
      aspect_ratios.push_back(v.at("aspect_ratio"));
    return ForwardingOedometer::predict(v, active);
  }
  mutable std::vector<double> aspect_ratios;
};
}  // namespace

TEST(DiagnosisRanking, APackingChangingEffectStartsFromTheBestOfAScan) {
  const FakeOedometer fake(FakeOedometer::default_tests());
  const TestSet measured = synthetic_measurement(
      fake, with_examples(FakeOedometer::reference_truth(), {"particle_shape"}), {"particle_shape"}, 5);
  const RecordingOedometer model(fake);
  DiagnosisSettings s;
  s.candidates.scan_points = 4;
  const FitResult fit = fit_model(model, measured, {"particle_shape"}, FakeOedometer::reference_truth(),
                                  [](const ResidualEntry&) { return true; }, s);
  // The scan: the sphere (the start), then (i - 1/2) / 4 of the unit range [1, 2.5], before
  // any optimizer step.
  ASSERT_GE(model.aspect_ratios.size(), 6u);
  const std::vector<double> grid{1.0, 1.1875, 1.5625, 1.9375, 2.3125};
  for (std::size_t i = 0; i < grid.size(); ++i) EXPECT_NEAR(model.aspect_ratios[i], grid[i], 1e-12);
  // The optimizer's first point is the grid value nearest the planted 1.6, not the sphere.
  EXPECT_NEAR(model.aspect_ratios[5], 1.5625, 1e-12);
  EXPECT_NEAR(fit.values.at("aspect_ratio"), 1.6, 0.05);
  EXPECT_EQ(fit.evaluations, static_cast<int>(model.aspect_ratios.size()) - 2);  // the sphere is the start  // the final residuals re-predict
}

TEST(DiagnosisRanking, AScannedRefitNeverEndsAboveTheBaseline) {
  // No shape in the "lab": every clump scores worse than the sphere. The descent starts at the
  // best clump of the scan (it is there to leave the sphere), and the sphere, kept as the
  // fallback, is where the refit ends.
  const FakeOedometer fake(FakeOedometer::default_tests());
  const TestSet measured = synthetic_measurement(fake, FakeOedometer::reference_truth(), {}, 5);
  const RecordingOedometer model(fake);
  DiagnosisSettings s;
  s.candidates.scan_points = 4;
  const std::function<bool(const ResidualEntry&)> all = [](const ResidualEntry&) { return true; };
  const FitResult baseline = fit_model(model, measured, {}, FakeOedometer::reference_truth(), all, s);
  const FitResult shape = fit_model(model, measured, {"particle_shape"}, baseline.values, all, s);
  // Predictions 1-5 are the scan (the sphere, then (i - 1/2) / 4 of [1, 2.8]); the sixth is
  // the optimizer's start: the best clump, the scan's first point 1.225.
  EXPECT_NEAR(model.aspect_ratios.at(5), 1.225, 1e-12);
  EXPECT_LE(shape.objective, baseline.objective * (1 + 1e-12));
  EXPECT_DOUBLE_EQ(shape.values.at("aspect_ratio"), 1.0);
}

TEST(DiagnosisRanking, ACandidateThatOnlyFinishesTheBaselineFitIsNotCredited) {
  // No effect in the "lab"; the baseline refit starts with G 60 % high and is cut to two
  // evaluations, as a short DEM budget leaves it. Every candidate refit then descends further
  // in G and would "explain" the gap the baseline fit left.
  const FakeOedometer fake(FakeOedometer::default_tests());
  const TestSet measured = synthetic_measurement(fake, FakeOedometer::reference_truth(), {}, 5);
  ParamValues start = FakeOedometer::reference_truth();
  start["shear_modulus"] *= 1.6;
  DiagnosisSettings s;
  s.baseline.max_evaluations = 2;
  s.candidates.prune_by_signature = false;
  s.holdout.mode = HoldoutMode::none;
  const DiagnosisResult stuck = diagnose(fake, measured, start, s);
  ASSERT_FALSE(stuck.null_verdict());
  EXPECT_TRUE(stuck.best.has_value()) << stuck.verdict;
  s.projection.project = true;
  const DiagnosisResult projected = diagnose(fake, measured, start, s);
  EXPECT_FALSE(projected.baseline_projected_from.empty());
  EXPECT_LT(projected.baseline.objective, projected.baseline_fit_objective);
  EXPECT_TRUE(projected.null_verdict()) << projected.verdict;
  EXPECT_FALSE(projected.best.has_value());
  EXPECT_NE(projected.verdict.find("no structured gap"), std::string::npos);
}

TEST(DiagnosisRanking, EveryEffectCanStartFromAScan) {
  // Wall friction does not change the packing: it is scanned only when asked to.
  const FakeOedometer fake(FakeOedometer::default_tests());
  const TestSet measured = synthetic_measurement(
      fake, with_examples(FakeOedometer::reference_truth(), {"wall_friction"}), {"wall_friction"}, 5);
  const std::function<bool(const ResidualEntry&)> all = [](const ResidualEntry&) { return true; };
  DiagnosisSettings s;
  s.candidates.scan_points = 4;
  s.optimizer.max_evaluations = 1;  // the fit reports its start
  const FitResult unscanned = fit_model(fake, measured, {"wall_friction"}, FakeOedometer::reference_truth(), all, s);
  EXPECT_DOUBLE_EQ(unscanned.values.at("wall_friction_ratio"), 1.0);
  s.candidates.scan_every_effect = true;
  const FitResult scanned = fit_model(fake, measured, {"wall_friction"}, FakeOedometer::reference_truth(), all, s);
  // Log scale over [0.25, 4]: the scan values 0.25 * 16^((i - 1/2) / 4), of which 0.354 is
  // nearest the planted 0.45. BOBYQA moves a start closer to a bound than its initial step
  // (0.15 of the unit box) out to that distance: 0.25 * 16^0.15 = 0.379.
  EXPECT_NEAR(scanned.values.at("wall_friction_ratio"), 0.25 * std::pow(16.0, 0.15), 1e-6);
  EXPECT_EQ(scanned.evaluations, unscanned.evaluations + 4);
  EXPECT_LT(scanned.objective, unscanned.objective);
}

TEST(DiagnosisRanking, AScanThatStepsTheBaselineLetsAClumpBedBeatTheSphere) {
  // The fake's clumps stiffen the bed and slow its recovery: a sphere baseline fitted to a
  // clump lab moves G and the frictions to compensate, and held there every clump of the scan
  // scores worse than the sphere. With the budget cut to the start, the fit reports the
  // scan's choice.
  const FakeOedometer fake(FakeOedometer::default_tests());
  const ParamValues truth = FakeOedometer::reference_truth();
  ParamValues planted = truth;
  planted["aspect_ratio"] = 2.2;
  const TestSet measured = synthetic_measurement(fake, planted, {"particle_shape"}, 5);
  const std::function<bool(const ResidualEntry&)> all = [](const ResidualEntry&) { return true; };
  DiagnosisSettings s;
  s.candidates.scan_points = 4;
  s.jacobian_step = 0.01;
  const FitResult baseline = fit_model(fake, measured, {}, truth, all, s);
  s.optimizer.max_evaluations = 1;
  const FitResult held = fit_model(fake, measured, {"particle_shape"}, baseline.values, all, s);
  s.candidates.scan_steps_baseline = true;
  const FitResult stepped = fit_model(fake, measured, {"particle_shape"}, baseline.values, all, s);
  EXPECT_DOUBLE_EQ(held.values.at("aspect_ratio"), 1.0);  // held at the baseline optimum, the sphere wins
  // Stepped, a clump wins the scan, and the fit starts from it with a lower objective (one
  // linear step on this nonlinear fake: 0.29 against the sphere's 0.48, from aspect ratio
  // 1.19 of the scan; the optimizer goes on from there).
  EXPECT_GT(stepped.values.at("aspect_ratio"), 1.1);
  EXPECT_LT(stepped.objective, 0.7 * held.objective);
  EXPECT_EQ(stepped.evaluations, held.evaluations + 4 + 4);  // the Jacobian's 4, one step per scan value
}

TEST(DiagnosisRanking, TheLeadingCandidatesGetASecondDescent) {
  // Wall friction planted; a budget of 8 LM predictions per fit (two Jacobians of a
  // 3-parameter fit, a DEM budget) leaves the wall-friction refit short of the planted ratio
  // 0.45 (measured: 0.59, 67 % of the gap closed). The second descent of the two leaders from
  // their optimum goes on (measured: 0.48, 91 %), and each keeps its lower objective.
  const FakeOedometer fake(FakeOedometer::default_tests());
  const TestSet measured = synthetic_measurement(
      fake, with_examples(FakeOedometer::reference_truth(), {"wall_friction"}), {"wall_friction"}, 5);
  DiagnosisSettings s;
  s.optimizer.algorithm = "lm";
  s.optimizer.max_evaluations = 8;
  s.candidates.prune_by_signature = false;
  s.holdout.mode = HoldoutMode::none;
  s.pairs.pool = 0;
  s.baseline.refit = false;
  const auto candidate = [](const DiagnosisResult& d, const std::string& label) {
    return *std::find_if(d.candidates.begin(), d.candidates.end(), [&](const Candidate& c) { return c.label == label; });
  };
  const DiagnosisResult once = diagnose(fake, measured, FakeOedometer::reference_truth(), s);
  s.polish.count = 2;
  s.polish.evaluations = 8;
  const DiagnosisResult twice = diagnose(fake, measured, FakeOedometer::reference_truth(), s);
  ASSERT_EQ(once.candidates.front().label, "wall_friction") << once.verdict;
  ASSERT_EQ(twice.candidates.front().label, "wall_friction") << twice.verdict;
  const Candidate a = candidate(once, "wall_friction"), b = candidate(twice, "wall_friction");
  EXPECT_LT(b.fit.objective, a.fit.objective);
  EXPECT_GT(b.reduction, a.reduction);
  EXPECT_GT(b.fit.evaluations, a.fit.evaluations);
  EXPECT_LT(std::abs(b.fit.values.at("wall_friction_ratio") - 0.45), std::abs(a.fit.values.at("wall_friction_ratio") - 0.45));
  // Only the two leaders (by objective after the first descent) descend again; the ranking is
  // among the fitted candidates (an effect the fake does not implement is skipped).
  std::vector<Candidate> ranked;
  std::copy_if(once.candidates.begin(), once.candidates.end(), std::back_inserter(ranked),
               [](const Candidate& c) { return c.fitted; });
  std::sort(ranked.begin(), ranked.end(), [](const Candidate& x, const Candidate& y) { return x.fit.objective < y.fit.objective; });
  for (std::size_t i = 0; i < ranked.size(); ++i) {
    const Candidate& again = candidate(twice, ranked[i].label);
    if (i < 2) {
      EXPECT_GT(again.fit.evaluations, ranked[i].fit.evaluations) << ranked[i].label;
      EXPECT_LE(again.fit.objective, ranked[i].fit.objective) << ranked[i].label;
    } else {
      EXPECT_EQ(again.fit.evaluations, ranked[i].fit.evaluations) << ranked[i].label;
    }
  }
}

namespace {
// The fake with a packing lottery: the beds a noise probe would have drawn.
class LotteryOedometer final : public ForwardingOedometer {
 public:
  using ForwardingOedometer::ForwardingOedometer;
  std::vector<TestSet> packing_lottery(const ParamValues& /*values*/) const override { return beds; }
  std::vector<TestSet> beds;
};

// A bed on which the baseline reproduces the lab exactly (a new fill that matches the lab's by
// chance), with the model's bands: it scores 0.
TestSet lucky_bed(const DiagnosisModel& model, const TestSet& measured) {
  TestSet bed = model.predict(FakeOedometer::reference_truth(), {});
  for (std::size_t t = 0; t < bed.size(); ++t) {
    bed[t].loading.displacement_m = measured[t].loading.displacement_m;
    bed[t].unloading.displacement_m = measured[t].unloading.displacement_m;
    for (auto& [name, value] : bed[t].observables)
      if (measured[t].observables.count(name)) value = measured[t].observables.at(name);
  }
  return bed;
}
}  // namespace

TEST(DiagnosisRanking, ACandidateThatRefillsTheBedMustBeatThePackingLottery) {
  const FakeOedometer fake(FakeOedometer::default_tests());
  LotteryOedometer model(fake);
  const TestSet shape_lab = synthetic_measurement(
      fake, with_examples(FakeOedometer::reference_truth(), {"particle_shape"}), {"particle_shape"}, 5);
  DiagnosisSettings s;
  s.candidates.scan_points = 4;
  const auto shape_of = [](const DiagnosisResult& d) {
    return *std::find_if(d.candidates.begin(), d.candidates.end(), [](const Candidate& c) { return c.label == "particle_shape"; });
  };
  // The lottery holds the baseline's own sphere bed: the clumps beat it.
  model.beds = {fake.predict(FakeOedometer::reference_truth(), {})};
  const DiagnosisResult fair = diagnose(model, shape_lab, model.nominal(), s);
  ASSERT_NE(fair.best_candidate(), nullptr) << fair.verdict;
  EXPECT_EQ(fair.best_candidate()->label, "particle_shape");
  EXPECT_TRUE(fair.best_candidate()->refills);
  EXPECT_EQ(fair.best_candidate()->lottery_beds, 1u);
  EXPECT_GT(fair.best_candidate()->lottery_best, fair.best_candidate()->fit.objective);
  // One more bed reproduces the lab: a new fill alone did as well as any clump could, so
  // shape is not supported (nor is any other candidate that refills the bed).
  model.beds.push_back(lucky_bed(model, shape_lab));
  const DiagnosisResult lucky = diagnose(model, shape_lab, model.nominal(), s);
  const Candidate shape = shape_of(lucky);
  EXPECT_EQ(shape.lottery_beds, 2u);
  EXPECT_DOUBLE_EQ(shape.lottery_best, 0.0);
  EXPECT_FALSE(shape.beats_lottery);
  EXPECT_FALSE(shape.supported);
  for (const auto& c : lucky.candidates) {
    if (!c.fitted) continue;
    EXPECT_EQ(c.refills, c.label.find("particle_shape") != std::string::npos ||
                             c.label.find("polydispersity") != std::string::npos) << c.label;
    if (c.refills) {
      EXPECT_FALSE(c.supported) << c.label;
    } else {
      EXPECT_EQ(c.lottery_beds, 0u) << c.label;  // drawn only for a candidate that refills
    }
  }
  EXPECT_TRUE(lucky.best_candidate() == nullptr || !lucky.best_candidate()->refills) << lucky.verdict;
  EXPECT_NE(candidate_table_markdown(lucky).find("| no: loses the packing lottery |"), std::string::npos);
  // The control binds only candidates that refill: planted wall friction is still found with
  // the lucky bed in the lottery.
  const TestSet wall_lab = synthetic_measurement(
      fake, with_examples(FakeOedometer::reference_truth(), {"wall_friction"}), {"wall_friction"}, 5);
  model.beds = {lucky_bed(model, wall_lab)};
  const DiagnosisResult wall = diagnose(model, wall_lab, model.nominal(), s);
  ASSERT_NE(wall.best_candidate(), nullptr) << wall.verdict;
  EXPECT_EQ(wall.best_candidate()->label, "wall_friction");
}

TEST(DiagnosisRanking, HeldOutFitsCanBeLimitedToTheLeader) {
  // One test: the loading-to-unloading hold-out. With every candidate held out, and with only
  // the first that explains the gap (a DEM budget): the same figures for that one (its folds
  // start from the same baseline fold optimum), NaN for the rest.
  const FakeOedometer model({FakeOedometer::default_tests().front()});
  const TestSet measured = synthetic_measurement(
      model, with_examples(FakeOedometer::reference_truth(), {"machine_compliance"}), {"machine_compliance"}, 3);
  DiagnosisSettings s;
  const DiagnosisResult all = diagnose(model, measured, model.nominal(), s);
  s.holdout.leaders = 1;
  const DiagnosisResult leader = diagnose(model, measured, model.nominal(), s);
  ASSERT_NE(leader.best_candidate(), nullptr) << leader.verdict;
  ASSERT_NE(all.best_candidate(), nullptr) << all.verdict;
  EXPECT_EQ(leader.best_candidate()->label, "machine_compliance");
  EXPECT_EQ(all.best_candidate()->label, "machine_compliance");
  EXPECT_DOUBLE_EQ(leader.heldout_before, all.heldout_before);
  EXPECT_DOUBLE_EQ(leader.best_candidate()->heldout_reduction, all.best_candidate()->heldout_reduction);
  std::size_t held_out = 0, fitted = 0;
  for (const auto& c : leader.candidates)
    if (c.fitted) {
      ++fitted;
      held_out += std::isfinite(c.heldout_after) ? 1 : 0;
    }
  EXPECT_EQ(held_out, 1u);
  EXPECT_GT(fitted, 1u);
  EXPECT_NE(leader.holdout_description.find("held-out fits for at most 1 candidate(s)"), std::string::npos);
  EXPECT_NE(leader.verdict.find("and the held-out gap by"), std::string::npos) << leader.verdict;
}

TEST(DiagnosisRanking, HeldOutFiguresCanBeReportedWithoutDeciding) {
  // Every candidate held out but none vetoed: the same support as with no hold-out at all,
  // and held-out figures besides.
  const FakeOedometer model({FakeOedometer::default_tests().front()});
  const TestSet measured = synthetic_measurement(
      model, with_examples(FakeOedometer::reference_truth(), {"contact_plasticity"}), {"contact_plasticity"}, 4);
  DiagnosisSettings s;
  s.holdout.mode = HoldoutMode::none;
  const DiagnosisResult without = diagnose(model, measured, model.nominal(), s);
  s.holdout.mode = HoldoutMode::by_branch;
  s.holdout.vetoes = false;
  const DiagnosisResult reported = diagnose(model, measured, model.nominal(), s);
  ASSERT_EQ(without.candidates.size(), reported.candidates.size());
  std::size_t held_out = 0;
  for (std::size_t i = 0; i < reported.candidates.size(); ++i) {
    const Candidate& a = without.candidates[i];
    const Candidate& b = reported.candidates[i];
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.supported, b.supported) << b.label;
    EXPECT_EQ(a.fitted, std::isnan(a.heldout_after)) << a.label;
    held_out += b.fitted && std::isfinite(b.heldout_after) ? 1 : 0;
  }
  EXPECT_GT(held_out, 1u);
  EXPECT_TRUE(std::isfinite(reported.heldout_before));
}
