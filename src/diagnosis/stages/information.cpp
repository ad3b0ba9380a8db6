// Stage 6: AICc and BIC of every fitted candidate against the baseline, on one effective
// sample size for all models; an effect that lowers AICc enough is supported; the candidates
// are ranked by AICc.
#include <algorithm>
#include <cmath>
#include <limits>

#include "diagnosis/stages/stages.hpp"
#include "numerics/statistics.hpp"

namespace graincal::diagnosis {

void rank_by_information_criteria(DiagnosisState& state) {
  DiagnosisResult& d = state.result;
  auto& fitted = state.fitted;
  // The lag-1 autocorrelation of the best-fitting model's residuals, the closest to the noise
  // (an under-fitted model's autocorrelation measures its misfit, not the noise).
  const auto by_objective = [](const Candidate& a, const Candidate& b) { return a.fit.objective < b.fit.objective; };
  const FitResult& closest = fitted.empty() ? d.baseline : std::min_element(fitted.begin(), fitted.end(), by_objective)->fit;
  std::vector<double> sequence;
  std::vector<std::size_t> block_starts;
  for (std::size_t i = 0; i < closest.residuals.size(); ++i) {
    const auto& r = closest.residuals[i];
    if (i > 0 && (r.test != closest.residuals[i - 1].test || r.unloading != closest.residuals[i - 1].unloading ||
                  !r.is_curve))
      block_starts.push_back(i);
    sequence.push_back(std::sqrt(r.weight) * r.value);
  }
  d.n = static_cast<double>(sequence.size());
  d.rho1 = std::clamp(lag1_autocorrelation(sequence, block_starts), 0.0, 0.99);  // negative: keep n
  d.n_eff = effective_sample_size(d.n, d.rho1);
  const std::size_t k0 = d.baseline.free_parameters.size();
  d.baseline_aicc = aicc(d.baseline.objective, d.n_eff, k0);
  d.baseline_bic = bic(d.baseline.objective, d.n_eff, k0);
  for (auto& c : fitted) {
    c.aicc = aicc(c.fit.objective, d.n_eff, c.k);
    c.bic = bic(c.fit.objective, d.n_eff, c.k);
    c.delta_aicc = c.aicc - d.baseline_aicc;
    c.delta_bic = c.bic - d.baseline_bic;
    c.refills = std::any_of(c.effects.begin(), c.effects.end(), [&](const std::string& e) { return state.model.refills(e); });
    c.supported = c.delta_aicc < -state.settings.support.min_aicc_improvement;
    c.heldout_after = c.heldout_reduction = std::numeric_limits<double>::quiet_NaN();
  }
  std::stable_sort(fitted.begin(), fitted.end(), [](const Candidate& a, const Candidate& b) { return a.aicc < b.aicc; });
}

}  // namespace graincal::diagnosis
