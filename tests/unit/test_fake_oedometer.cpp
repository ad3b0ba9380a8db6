// The analytic fake must honour the residual signatures the effects declare: otherwise the
// self-check would test the fake against itself rather than the diagnosis logic.
#include <gtest/gtest.h>

#include <cmath>

#include "diagnosis/residuals.hpp"
#include "diagnosis/effects/registry.hpp"
#include "support/fake_oedometer.hpp"

using namespace graincal;
using namespace graincal::diagnosis;

namespace {
// Mean of (with effect - without) per feature of the first test, normalised as residuals.
std::map<std::string, double> shift_by_feature(const TestSet& with, const TestSet& without) {
  const auto r = compute_residuals(with, without, SegmentSettings{});
  std::map<std::string, double> sum;
  std::map<std::string, int> n;
  for (const auto& e : r)
    if (e.test == 0) {
      sum[e.feature] += e.value;
      n[e.feature]++;
    }
  for (auto& [f, s] : sum) s /= n[f];
  return sum;
}
}  // namespace

TEST(FakeOedometer, EveryEffectMovesItsSignatureFeaturesInTheDeclaredDirection) {
  const FakeOedometer model(FakeOedometer::default_tests());
  const ParamValues truth = FakeOedometer::reference_truth();
  const TestSet plain = predict_with_effects(model, truth, {});
  for (const Effect& effect : effect_registry()) {
    if (!supports(model, effect)) continue;  // the fake has formulas for some effects only
    ParamValues v = truth;
    const ParamSpec& p = effect.parameters.front();
    // Raise the parameter from absent towards its upper bound (the declared direction).
    v[p.name] = p.absent + 0.5 * (p.upper - p.absent);
    const auto shift = shift_by_feature(predict_with_effects(model, v, {effect.name}), plain);
    for (const auto& s : effect.signature) {
      ASSERT_TRUE(shift.count(s.feature)) << effect.name << " " << s.feature;
      const double moved = shift.at(s.feature);
      // 1e-4 relative: well above round-off, well below the smallest declared shift.
      if (s.direction == Direction::raises) EXPECT_GT(moved, 1e-4) << effect.name << " " << s.feature;
      else EXPECT_LT(moved, -1e-4) << effect.name << " " << s.feature;
    }
  }
}

TEST(FakeOedometer, AbsentEffectsChangeNothing) {
  const FakeOedometer model(FakeOedometer::default_tests());
  ParamValues v = FakeOedometer::reference_truth();
  std::vector<std::string> all;
  for (const Effect& effect : effect_registry()) {
    if (!supports(model, effect)) continue;
    all.push_back(effect.name);
    v[effect.parameters.front().name] = effect.parameters.front().absent;
  }
  const auto r = compute_residuals(predict_with_effects(model, v, all),
                                   predict_with_effects(model, FakeOedometer::reference_truth(), {}), SegmentSettings{});
  for (const auto& e : r) EXPECT_NEAR(e.value, 0.0, 1e-12) << e.test_name << " " << e.feature;
}

TEST(FakeOedometer, LoadingIsMonotoneAndUnloadingEndsAtAResidual) {
  const FakeOedometer model(FakeOedometer::default_tests());
  for (const auto& t : model.predict(FakeOedometer::reference_truth(), {})) {
    for (std::size_t i = 1; i < t.loading.size(); ++i) EXPECT_GT(t.loading.displacement_m[i], t.loading.displacement_m[i - 1]);
    EXPECT_GT(t.unloading.displacement_m.back(), 0.0);
    EXPECT_LT(t.unloading.displacement_m.back(), t.loading.displacement_m.back());
    EXPECT_GT(t.observables.at(observable::hysteresis_area), 0.0);
  }
}
