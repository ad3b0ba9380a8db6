#pragma once
// The lateral pressure ratio K of an oedometer test, as a lab with an instrumented side wall
// measures it (EN 1991-4:2006 Annex C: the ratio of horizontal to vertical stress in a
// laterally constrained sample under vertical load).
#include "core/result.hpp"
#include "core/scenario.hpp"

namespace graincal {

double cross_section_area_m2(const Oedometer& apparatus);  // pi D^2 / 4 (a chamber: width x thickness)
// Mean radial pressure on the side wall in contact with a bed of height h: F_r / (pi D h)
// (a chamber: the four walls' normal forces over 2 (width + thickness) h).
double lateral_pressure_pa(double wall_radial_force_n, double bed_height_m, const Oedometer& apparatus);

// K over the virgin loading from `from_fraction` of the peak piston force to the peak:
// sum of sigma_h / sum of sigma_v over those rows (a force-weighted mean, steadier than one
// row), with sigma_h = F_radial / (pi D h), h the piston height (the bed top while loading),
// and sigma_v = F_piston / (pi D^2 / 4). NaN when no loading row qualifies.
double lateral_pressure_ratio_loading(const TimeSeries& series, const Oedometer& apparatus, double from_fraction = 0.5);

// The share of the piston force that reaches a load cell under the base over the same rows:
// sum F_base / sum F_piston (Janssen 1895: exp(-4 mu_w K H / D) with fully mobilised wall
// friction mu_w). NaN when no loading row qualifies.
double base_to_piston_ratio_loading(const TimeSeries& series, double from_fraction = 0.5);

}  // namespace graincal
