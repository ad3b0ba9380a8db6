#include "diagnosis/diagnosis.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <utility>

#include "diagnosis/observer.hpp"

#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {

double excess_gap(const std::vector<ResidualEntry>& r) {
  std::map<std::pair<std::size_t, std::string>, std::pair<double, double>> by_feature;  // misfit, floor
  for (const auto& e : r) {
    auto& [misfit, floor] = by_feature[{e.test, e.feature}];
    misfit += e.weight * e.value * e.value;
    floor += e.weight * e.band * e.band;
  }
  double excess = 0;
  for (const auto& [key, part] : by_feature) excess += std::max(0.0, part.first - part.second);
  return std::sqrt(excess);
}

std::string signature_mismatch(const Effect& effect, const WhereAnalysis& where) {
  std::vector<std::string> flagged, wrong_way;
  for (const auto& f : where.pooled) {
    if (!f.flagged()) continue;
    flagged.push_back(f.feature);
    // residual = sim - meas < 0: the model is too low there, the effect must raise it.
    const Direction needed = f.mean < 0 ? Direction::raises : Direction::lowers;
    if (effect.can_move(f.feature, needed)) return "";
    if (effect.moves(f.feature)) wrong_way.push_back(f.feature);
  }
  auto join = [](const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
    return s;
  };
  if (!wrong_way.empty()) return "moves " + join(wrong_way) + " only in the direction opposite to the residual";
  return "its signature touches none of the flagged features (" + join(flagged) + ")";
}

DiagnosisResult diagnose(const DiagnosisModel& model, const TestSet& measured, const ParamValues& baseline_start,
                         const DiagnosisSettings& settings) {
  DiagnosisState state(model, measured, settings);
  using Stage = void (*)(DiagnosisState&);
  const std::vector<std::pair<const char*, Stage>> stages = {
      {"candidates", fit_single_candidates},   {"projection on the baseline", project_candidates_on_baseline},
      {"second descent of the leaders", polish_leaders}, {"pairs", fit_pairs},
      {"information criteria", rank_by_information_criteria}, {"packing lottery", play_packing_lottery},
      {"held-out fits", check_holdout},        {"verdict", reach_verdict}};
  const std::size_t count = stages.size() + 2;
  if (settings.observer) settings.observer->stage_started("baseline", 1, count);
  fit_baseline(state, baseline_start);
  for (std::size_t i = 0; i < stages.size() && !state.finished; ++i) {
    if (settings.observer) settings.observer->stage_started(stages[i].first, i + 2, count);
    stages[i].second(state);
  }
  // Only where candidates were fitted can two models explain the data equally.
  if (settings.decisive.enabled && !state.result.candidates.empty()) {
    if (settings.observer) settings.observer->stage_started("which test would decide", count, count);
    suggest_decisive_test(state);
  }
  return std::move(state.result);
}

}  // namespace graincal::diagnosis
