#pragma once
// The representative elementary volume of a thickness series: the thinnest specimen from which
// on every quantity agrees with the thickest one within a margin, judged against the
// packing-seed scatter.
#include <cstddef>
#include <string>
#include <vector>

#include "numerics/statistics.hpp"

namespace graincal {

struct RevQuantity {
  std::string key, label, unit;  // e.g. "porosity", "porosity", "1"
  double display_scale = 1;      // unit of the tables = SI value * this (MPa: 1e-6)
  std::vector<std::vector<double>> values;  // [thickness][seed]; failed runs are left out
  // Filled by decide_rev:
  std::vector<MeanAndDeviation> statistics;  // per thickness
  std::vector<double> p_value;               // Welch's test against the thickest; NaN: not testable
  std::vector<double> equivalence_p_value;   // the equivalence test against the thickest
  std::size_t first_representative = 0;      // index of the thinnest representative thickness
  // Where the thickness below first_representative fails for want of seeds (its mean within the
  // margin, its scatter too wide): about how many seeds per thickness would show the agreement
  // (80 % power); 0 where its mean lies outside the margin or nothing is below.
  double seeds_to_decide = 0;
};

RevQuantity rev_quantity(std::string key, std::string label, std::string unit = "", double display_scale = 1,
                         std::vector<std::vector<double>> values = {});

struct RevDecision {
  std::vector<double> thicknesses_m;  // ascending
  std::vector<RevQuantity> quantities;
  double significance = 0.05;
  double equivalence_margin = 0.1;  // relative to the thickest's mean
  std::size_t first_representative = 0;  // over every quantity
  double rev_thickness_m() const { return thicknesses_m.at(first_representative); }
  // The thinnest representative is the thickest tested: no thinner specimen matches it, and
  // the REV may be larger than the series reaches.
  bool open_ended() const { return first_representative + 1 == thicknesses_m.size(); }
  std::string test_description() const;
};

// Thickness i is representative for a quantity when for it and every thicker j the equivalence
// test of its seeds against the thickest's shows that the means agree within
// equivalence_margin times the thickest's mean (p < significance). Agreement has to be shown:
// a difference not found for want of seeds does not count, and a difference found but smaller
// than the margin (the wall effect on porosity never vanishes quite) does not disqualify.
// Welch's test of any difference is reported beside it. The REV is the largest of the
// quantities' first representative thicknesses.
RevDecision decide_rev(std::vector<double> thicknesses_m, std::vector<RevQuantity> quantities, double significance,
                       double equivalence_margin);

}  // namespace graincal
