#include "diagnosis/selfcheck.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include <fmt/format.h>

#include "core/error.hpp"
#include "diagnosis/effects/registry.hpp"

namespace graincal::diagnosis {

TestSet synthetic_measurement(const DiagnosisModel& model, const ParamValues& values,
                              const std::vector<std::string>& effects, unsigned seed) {
  TestSet tests = predict_with_effects(model, values, effects);
  std::mt19937 rng(seed);
  std::normal_distribution<double> unit_normal(0.0, 1.0);
  for (auto& t : tests) {
    for (auto* branch : {&t.loading, &t.unloading}) {
      for (std::size_t i = 0; i < branch->size(); ++i)
        branch->displacement_m[i] += (i < branch->scatter_m.size() ? branch->scatter_m[i] : 0.0) * unit_normal(rng);
      branch->scatter_m.clear();
    }
    for (auto& [name, value] : t.observables) {
      const auto s = t.observable_scatter.find(name);
      if (s != t.observable_scatter.end()) value += s->second * unit_normal(rng);
    }
    t.observable_scatter.clear();
  }
  return tests;
}

std::vector<std::string> planted_cases(const DiagnosisModel& model, const std::vector<std::string>& effects,
                                       bool include_null) {
  std::vector<std::string> planted;
  if (include_null) planted.push_back("none");
  if (effects.empty()) {
    for (const Effect& e : effect_registry())
      if (supports(model, e)) planted.push_back(e.name);
  } else {
    planted.insert(planted.end(), effects.begin(), effects.end());
  }
  return planted;
}

std::vector<PlannedCase> self_check_plan(const DiagnosisModel& model, const std::vector<std::string>& effects,
                                         bool include_null, const std::vector<std::string>& withheld) {
  std::vector<PlannedCase> plan;
  // Withheld cases alone (and the null case) unless ordinary ones are named too.
  const bool ordinary = withheld.empty() || !effects.empty();
  for (const auto& name : planted_cases(model, effects, include_null))
    if (ordinary || name == "none") plan.push_back({name, false});
  for (const auto& name : withheld) {
    if (name == "none") throw ConfigError("self-check: 'none' cannot be withheld (it plants nothing)");
    find_effect(name);  // throws for an unknown effect
    plan.push_back({name, true});
  }
  return plan;
}

std::string case_label(const std::string& planted, bool withheld) { return withheld ? planted + " withheld" : planted; }

namespace {
std::string row_label(const SelfCheckCase& c) {
  const std::string label = case_label(c.planted, c.withheld);
  return c.corrected_by.empty() ? label : label + " (" + c.corrected_by + ")";
}
}  // namespace

DiagnosisSettings case_settings(const DiagnosisSettings& base, const PlannedCase& c) {
  DiagnosisSettings s = base;
  if (c.withheld)
    s.candidates.not_candidates[c.planted] = "withheld by the self-check (leave one effect out: it is planted in the lab)";
  return s;
}

unsigned case_noise_seed(unsigned base, const std::string& planted) {
  if (planted == "none") return base;
  const auto& effects = effect_registry();
  for (std::size_t i = 0; i < effects.size(); ++i)
    if (effects[i].get().name == planted) return base + 1 + static_cast<unsigned>(i);
  return base + 1 + static_cast<unsigned>(effects.size());
}

bool parameter_recovered(const ParamSpec& spec, double fitted, double sigma, double truth) {
  if (spec.log_scale && fitted > 0 && truth > 0)  // relative error against the log range
    return std::abs(std::log(fitted / truth)) <= std::max(2 * sigma / fitted, 0.05 * std::log(spec.upper / spec.lower));
  return std::abs(fitted - truth) <= std::max(2 * sigma, 0.05 * (spec.upper - spec.lower));
}

void score_case(SelfCheckCase& c, const DiagnosisResult& d, const ParamSpec* spec) {
  const Candidate* best = d.best_candidate();
  // "unexplained gap": flagged, but no candidate explains it (on the null case still a flag).
  c.diagnosed = best ? best->label : d.null_verdict() ? "none" : "unexplained gap";
  c.partial = best && d.partial;
  // Withheld: no other effect as the full explanation (a partial one states what is left).
  c.correct = c.withheld ? c.diagnosed == "unexplained gap" || c.partial : c.diagnosed == c.planted;
  c.verdict = d.verdict;
  if (!best) return;
  c.gap_reduction = best->reduction;
  c.excess_reduction = best->excess_reduction;
  c.heldout_reduction = best->heldout_reduction;
  for (const auto& p : best->extra_parameters)
    if (spec && p.name == spec->name) {
      c.fitted_value = p.value;
      c.sigma = p.sigma;
      c.recovered = parameter_recovered(*spec, p.value, p.sigma, c.true_value);
    }
}

void score_corrected_case(SelfCheckCase& c, const std::string& corrected_by, double measured, double relative_tolerance) {
  c.corrected_by = corrected_by;
  c.correct = c.diagnosed == "none";
  c.fitted_value = measured;
  c.sigma = 0;
  c.recovered = std::abs(measured - c.true_value) <= relative_tolerance * std::abs(c.true_value);
}

void score_truth(SelfCheckCase& c, const DiagnosisResult& d, const DiagnosisModel& model, const TestSet& measured,
                 const ParamValues& truth, const std::vector<std::string>& effects) {
  c.baseline_objective = d.baseline.objective;
  for (const auto& candidate : d.candidates)
    if (candidate.fitted && candidate.label == c.planted) c.planted_fit_objective = candidate.fit.objective;
  const auto residuals = compute_residuals(predict_with_effects(model, truth, effects), measured, d.segments);
  c.truth_objective = weighted_sum_of_squares(residuals, [](const ResidualEntry&) { return true; });
  c.truth_reduction = d.baseline.objective > 0 ? 1 - std::sqrt(c.truth_objective / d.baseline.objective) : 0.0;
}

SelfCheckResult run_self_check(const DiagnosisModel& model, const SelfCheckSettings& settings) {
  const std::vector<PlannedCase> plan =
      self_check_plan(model, settings.effects, settings.include_null, settings.withheld);
  SelfCheckResult result;
  for (const PlannedCase& planned : plan) {
    SelfCheckCase c;
    c.planted = planned.planted;
    c.withheld = planned.withheld;
    ParamValues truth = settings.truth;
    std::vector<std::string> effects;
    const ParamSpec* spec = nullptr;
    if (c.planted != "none") {
      const Effect& effect = find_effect(c.planted);
      spec = &effect.parameters.front();
      for (const auto& p : effect.parameters) truth[p.name] = p.example;
      effects = {c.planted};
      c.parameter = spec->name;
      c.true_value = spec->example;
    }
    const TestSet measured = synthetic_measurement(model, truth, effects, case_noise_seed(settings.noise_seed, c.planted));
    const DiagnosisResult d = diagnose(model, measured, model.nominal(), case_settings(settings.diagnosis, planned));
    score_case(c, d, spec);
    score_truth(c, d, model, measured, truth, effects);
    result.cases.push_back(std::move(c));
  }
  return result;
}

std::size_t SelfCheckResult::correct() const {
  return static_cast<std::size_t>(std::count_if(cases.begin(), cases.end(), [](const auto& c) { return c.correct; }));
}

std::string SelfCheckResult::confusion_table() const {
  std::vector<std::string> rows, columns;
  std::map<std::pair<std::string, std::string>, int> counts;
  for (const auto& c : cases) {
    const std::string row = row_label(c);
    if (std::find(rows.begin(), rows.end(), row) == rows.end()) rows.push_back(row);
    counts[{row, c.diagnosed}]++;
  }
  for (const auto& c : cases)
    if (!c.withheld && std::find(columns.begin(), columns.end(), c.planted) == columns.end()) columns.push_back(c.planted);
  for (const auto& c : cases)
    if (std::find(columns.begin(), columns.end(), c.diagnosed) == columns.end()) columns.push_back(c.diagnosed);
  std::string out = "| planted \\ diagnosed |";
  for (const auto& col : columns) out += fmt::format(" {} |", col);
  out += "\n|---|";
  for (std::size_t i = 0; i < columns.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& row : rows) {
    out += fmt::format("| {} |", row);
    for (const auto& col : columns) {
      const auto it = counts.find({row, col});
      out += fmt::format(" {} |", it == counts.end() ? 0 : it->second);
    }
    out += "\n";
  }
  return out;
}

std::string SelfCheckResult::summary_table() const {
  std::string out =
      "| planted | diagnosed | correct | gap reduction | excess-gap reduction | held-out reduction | parameter | true | "
      "fitted | sigma | recovered | objective: baseline / planted refit / truth | reduction at the truth | "
      "started from |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& c : cases)
    out += fmt::format("| {} | {} | {} | {:.0f} % | {:.0f} % | {:.0f} % | {} | {:.4g} | {:.4g} | {:.2g} | {} | {:.4g} / {:.4g} / {:.4g} | "
                       "{:.0f} % | {} |\n",
                       row_label(c), c.partial ? c.diagnosed + " (partial)" : c.diagnosed,
                       c.correct ? "yes" : "NO", 100 * c.gap_reduction, 100 * c.excess_reduction,
                       100 * c.heldout_reduction, c.parameter.empty() ? "-" : c.parameter, c.true_value, c.fitted_value,
                       c.sigma, c.parameter.empty() ? "-" : (c.recovered ? "yes" : "no"), c.baseline_objective,
                       c.planted_fit_objective, c.truth_objective, 100 * c.truth_reduction,
                       c.started_from.empty() ? "the truth" : c.started_from);
  return out;
}

}  // namespace graincal::diagnosis
