// Multi-fidelity confirmation (diagnosis/confirm.hpp) on the analytic fake: a reference model
// equal to the explored one confirms the diagnosis with the same numbers; one that does not
// carry the named effect (its predictions ignore it) does not confirm it.
#include <gtest/gtest.h>

#include "diagnosis/confirm.hpp"
#include "diagnosis/effects/registry.hpp"
#include "diagnosis/selfcheck.hpp"
#include "support/fake_oedometer.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {

// The fake, blind to one effect: it claims the effect and predicts as if it were absent.
class BlindTo final : public DiagnosisModel {
 public:
  BlindTo(const DiagnosisModel& inner, std::string effect) : inner_(inner), effect_(std::move(effect)) {}
  std::string name() const override { return "fake blind to " + effect_; }
  std::vector<ParamSpec> baseline_parameters() const override { return inner_.baseline_parameters(); }
  ParamValues nominal() const override { return inner_.nominal(); }
  bool implements(const std::string& effect_name) const override { return inner_.implements(effect_name); }
  TestSet predict(const ParamValues& values, const std::vector<std::string>& active) const override {
    std::vector<std::string> kept;
    for (const auto& e : active)
      if (e != effect_) kept.push_back(e);
    return inner_.predict(values, kept);
  }

 private:
  const DiagnosisModel& inner_;
  std::string effect_;
};

ParamValues with_example(ParamValues v, const std::string& effect) {
  for (const auto& p : find_effect(effect).parameters) v[p.name] = p.example;
  return v;
}

// Wall friction planted in the fake's synthetic data, and the fake's diagnosis of it.
struct Diagnosed {
  FakeOedometer model{FakeOedometer::default_tests()};
  TestSet measured =
      synthetic_measurement(model, with_example(FakeOedometer::reference_truth(), "wall_friction"), {"wall_friction"}, 5);
  DiagnosisResult d = diagnose(model, measured, model.nominal());
};

}  // namespace

TEST(DiagnosisConfirm, TheSameModelConfirmsWithTheSameNumbers) {
  const Diagnosed x;
  const auto& [model, measured, d] = x;
  ASSERT_NE(d.best_candidate(), nullptr) << d.verdict;
  ASSERT_EQ(d.best_candidate()->label, "wall_friction");
  const Confirmation c = confirm_diagnosis(d, model, model, measured, d.segments, 2);
  ASSERT_EQ(c.fits.size(), 3u);  // the baseline and two leaders
  EXPECT_EQ(c.predictions, 3);
  EXPECT_EQ(c.fits[0].label, "baseline");
  EXPECT_EQ(c.fits[1].label, "wall_friction");
  for (const auto& f : c.fits) {
    EXPECT_DOUBLE_EQ(f.gap_explored, f.gap_confirmed) << f.label;
    EXPECT_DOUBLE_EQ(f.excess_explored, f.excess_confirmed) << f.label;
  }
  // The explored numbers are the diagnosis's own.
  EXPECT_NEAR(c.fits[0].gap_explored, d.gap_before, 1e-12);
  EXPECT_NEAR(c.fits[1].reduction_explored, d.best_candidate()->reduction, 1e-12);
  EXPECT_TRUE(c.agrees);
  EXPECT_NE(c.summary.find("the reference confirms it"), std::string::npos) << c.summary;
}

TEST(DiagnosisConfirm, AReferenceWithoutTheEffectDoesNotConfirmIt) {
  const Diagnosed x;
  const auto& [model, measured, d] = x;
  ASSERT_NE(d.best_candidate(), nullptr) << d.verdict;
  const BlindTo reference(model, "wall_friction");
  const Confirmation c = confirm_diagnosis(d, model, reference, measured, d.segments, 1);
  ASSERT_EQ(c.fits.size(), 2u);
  EXPECT_GT(c.fits[1].reduction_explored, 0.5);
  // Blind to the effect, the reference scores the candidate's baseline parameters alone:
  // they sit where the effect's fit moved them, so they close little or make it worse.
  EXPECT_LT(c.fits[1].reduction_confirmed, 0.5 * c.fits[1].reduction_explored);
  EXPECT_FALSE(c.agrees);
  EXPECT_NE(c.summary.find("does NOT confirm it"), std::string::npos) << c.summary;
}
