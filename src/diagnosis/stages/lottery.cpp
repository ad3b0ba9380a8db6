// Stage 7: the packing lottery. A candidate that refills the bed draws a new packing with
// every value it tries, and on a lab bed the model never filled one of them can match it by
// chance; it keeps its support only if it beats the baseline model at its own baseline
// parameters on every other bed the model has (DiagnosisModel::packing_lottery), and the
// best of as many new fills as its fit drew would reach it with chance below alpha.
#include "diagnosis/observer.hpp"
#include "diagnosis/stages/stages.hpp"
#include "numerics/statistics.hpp"

namespace graincal::diagnosis {

void play_packing_lottery(DiagnosisState& state) {
  const DiagnosisSettings& settings = state.settings;
  if (!settings.lottery.enabled) return;
  for (auto& c : state.fitted) {
    if (!(c.refills && c.supported)) continue;  // drawn only where it decides
    ParamValues at;
    for (const auto& spec : state.result.baseline.free_parameters) at[spec.name] = c.fit.values.at(spec.name);
    std::vector<double> lottery;
    for (const TestSet& bed : state.model.packing_lottery(at)) {
      lottery.push_back(weighted_sum_of_squares(compute_residuals(bed, state.measured, settings.segments), kAllResiduals));
      if (!(lottery.back() >= c.lottery_best)) c.lottery_best = lottery.back();
    }
    c.lottery_beds = lottery.size();
    c.lottery_p = lottery_p_value(lottery, c.fit.objective, c.fit.evaluations);
    // NaN (no lottery, or too few beds for a p-value): the best bed alone decides.
    c.beats_lottery = !(c.fit.objective >= c.lottery_best) && !(c.lottery_p >= settings.lottery.alpha);
    c.supported = c.beats_lottery;
    if (c.lottery_beds > 0 && settings.observer) settings.observer->lottery_drawn(c);
  }
}

}  // namespace graincal::diagnosis
