// Stage 9: the best supported candidate that closes enough of the gap beyond the noise
// explains it; its extra parameters with their uncertainty, and the verdict in words.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "diagnosis/stages/stages.hpp"

namespace graincal::diagnosis {

std::string unexplained_gap_verdict(const std::string& where_text, const std::vector<Candidate>& candidates) {
  // Named: the supported candidate that comes closest to explaining (the most excess closed),
  // not the AICc leader (on the example compliance, 33 %, ranked above wall friction, 49 %).
  const Candidate* closest = nullptr;
  for (const auto& c : candidates)
    if (c.supported && (!closest || c.excess_reduction > closest->excess_reduction)) closest = &c;
  return fmt::format("{}; no candidate effect explains it", where_text.empty() ? "there is a structured gap" : where_text) +
         (closest ? fmt::format(" (the closest, {}, closes only {:.0f} % of the gap beyond packing noise)", closest->label,
                                100 * closest->excess_reduction)
                  : " (none lowers AICc without raising the held-out error or losing the packing lottery)");
}

void reach_verdict(DiagnosisState& state) {
  DiagnosisResult& d = state.result;
  for (auto& c : state.fitted) c.explains = c.supported && c.excess_reduction >= state.settings.support.explain_threshold;
  d.candidates = std::move(state.fitted);
  for (std::size_t i = 0; i < d.candidates.size(); ++i)
    if (!d.best && d.candidates[i].explains) d.best = i;
  d.candidates.insert(d.candidates.end(), state.skipped.begin(), state.skipped.end());
  state.finished = true;
  if (!d.best) {
    d.verdict = unexplained_gap_verdict(d.where_text, d.candidates);
    return;
  }
  Candidate& best = d.candidates[*d.best];
  d.after = locate_gap(best.fit.residuals, state.settings.segments);
  for (auto& p : parameter_uncertainty(state.model, state.measured, best.fit, d.n_eff, state.settings))
    if (!d.baseline.values.count(p.name)) best.extra_parameters.push_back(p);
  // A full explanation leaves the noise: a gap still flagged after it makes it a partial one
  // (leave one effect out: on the analytic fake the closest stand-ins closed 73-83 % of the
  // gap beyond the noise and left it flagged in nine features; docs/decisions/0012).
  const auto flagged = std::count_if(d.after.pooled.begin(), d.after.pooled.end(),
                                     [](const FeatureStats& f) { return f.flagged(); });
  d.partial = static_cast<std::size_t>(flagged) >= state.settings.support.partial_min_flagged;
  const bool single = best.effects.size() == 1;
  const std::string part = d.partial ? " part of it" : " it";
  const std::string which = single ? best.label + " explains" + part
                                   : best.effects[0] + " together with " + best.effects[1] + " explain" + part;
  d.verdict = fmt::format("{}; {}; adding {} shrinks the total gap by {:.0f} %",
                          d.where_text.empty() ? "there is a structured gap" : d.where_text, which, single ? "it" : "them",
                          100 * best.reduction);
  if (std::isfinite(best.heldout_reduction))
    d.verdict += best.heldout_reduction >= 0
                     ? fmt::format(" and the held-out gap by {:.0f} %", 100 * best.heldout_reduction)
                     : fmt::format(", but the held-out gap grows by {:.0f} % (fitted without the held-out data it "
                                   "predicts them worse than the baseline)",
                                   -100 * best.heldout_reduction);
  if (d.partial)
    d.verdict += fmt::format("; it closes {:.0f} % of the gap beyond packing noise and leaves a structured gap: {}",
                             100 * best.excess_reduction, describe_where(d.after, "what is left"));
}

}  // namespace graincal::diagnosis
