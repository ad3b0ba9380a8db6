#include "analysis/rev_decision.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace graincal {

RevQuantity rev_quantity(std::string key, std::string label, std::string unit, double display_scale,
                         std::vector<std::vector<double>> values) {
  RevQuantity q;
  q.key = std::move(key);
  q.label = std::move(label);
  q.unit = std::move(unit);
  q.display_scale = display_scale;
  q.values = std::move(values);
  return q;
}

std::string RevDecision::test_description() const {
  return fmt::format(
      "each thickness's packing seeds against the thickest's: agreement within +-{1:g} % of the thickest's mean by the "
      "two one-sided tests at {0:g} % (p 'eq'); a thickness is representative when it and every thicker one agree on "
      "every quantity (p: Welch's two-sided test of any difference, for information)",
      100 * significance, 100 * equivalence_margin);
}

RevDecision decide_rev(std::vector<double> thicknesses_m, std::vector<RevQuantity> quantities, double significance,
                       double equivalence_margin) {
  if (thicknesses_m.empty()) throw std::invalid_argument("decide_rev: no thickness");
  if (!std::is_sorted(thicknesses_m.begin(), thicknesses_m.end()))
    throw std::invalid_argument("decide_rev: thicknesses must ascend");
  RevDecision d;
  d.thicknesses_m = std::move(thicknesses_m);
  d.significance = significance;
  d.equivalence_margin = equivalence_margin;
  const std::size_t n = d.thicknesses_m.size(), last = n - 1;
  for (RevQuantity& q : quantities) {
    if (q.values.size() != n) throw std::invalid_argument("decide_rev: " + q.key + " needs one value list per thickness");
    q.statistics.clear();
    q.p_value.clear();
    q.equivalence_p_value.clear();
    for (std::size_t i = 0; i < n; ++i) q.statistics.push_back(mean_and_deviation(q.values[i]));
    const double margin = equivalence_margin * std::fabs(q.statistics[last].mean);
    for (std::size_t i = 0; i < n; ++i) {
      q.p_value.push_back(i == last ? 1.0 : welch_t_test_p_value(q.values[i], q.values[last]));
      q.equivalence_p_value.push_back(i == last ? 0.0 : welch_equivalence_p_value(q.values[i], q.values[last], margin));
    }
    q.first_representative = last;
    while (q.first_representative > 0 && q.values[last].size() >= 2) {
      if (!(q.equivalence_p_value[q.first_representative - 1] < significance)) break;
      --q.first_representative;
    }
    q.seeds_to_decide = 0;
    if (q.first_representative > 0) {
      // The normal approximation of the equivalence test's power (Chow, Shao and Wang 2008,
      // Sample Size Calculations in Clinical Research, sec. 3.2): n per group =
      // (z_(1-alpha) + z_(0.8))^2 (s_a^2 + s_b^2) / (margin - |d|)^2.
      const std::size_t i = q.first_representative - 1;
      const MeanAndDeviation& a = q.statistics[i];
      const MeanAndDeviation& b = q.statistics[last];
      const double gap = margin - std::fabs(a.mean - b.mean);
      const double z = normal_quantile(1 - significance) + normal_quantile(0.8);
      if (gap > 0 && std::isfinite(a.standard_deviation) && std::isfinite(b.standard_deviation))
        q.seeds_to_decide = std::ceil(z * z * (a.standard_deviation * a.standard_deviation + b.standard_deviation * b.standard_deviation) /
                                      (gap * gap));
    }
    d.first_representative = std::max(d.first_representative, q.first_representative);
  }
  d.quantities = std::move(quantities);
  return d;
}

}  // namespace graincal
