#pragma once
// Contact plasticity as graincal runs it on both engines: the EEPA normal law (Thakur et al.,
// Granular Matter 16:383-400, 2014; LIGGGHTS `edinburgh`, /usr/include/liggghts/
// normal_model_edinburgh.h) with no adhesion and exponents 1.5, so that loading follows Hertz.
// Mixed once per pair here (the Ip2 step); native/normal_edinburgh.hpp is the law.
#include "core/pair_coefficients.hpp"

namespace graincal {

// edinburgh's damping gamma = sqrt(4 m* kn / (1 + (pi / ln e)^2)) with kn = 4/3 E* sqrt(R*) in
// N/m^1.5 is over ten times Hertz's at oedometer overlaps; graincal passes the restitution that
// gives Hertz's normal damping at a reference overlap of this fraction of the mean radius
// (docs/decisions/0004-liggghts-contact-laws-and-clumps.md).
inline constexpr double kEepaReferenceOverlapRatio = 0.002;
double edinburgh_restitution(double restitution, double reference_overlap_m);
// rolling_model_cdt.h takes the normal force as kn delta, and edinburgh's kn = 4/3 E* sqrt(R*)
// is in N/m^1.5, so its torque is the contact force's over sqrt(delta), delta in metres (918
// times at a 4 mm grain's resting overlap: tests/golden/impact/eepa_rolling_cdt_torque.toml).
// graincal passes mu_r sqrt(delta_ref), which gives the torque mu_r F R at the reference overlap.
double edinburgh_rolling_friction(double rolling_friction, double reference_overlap_m);
// The pair properties edinburgh is given for the material's: restitution and rolling friction
// converted at the reference overlap, friction as it is.
PairProperties edinburgh_pair_properties(const PairProperties& material, double reference_overlap_m);

// The pair's EEPA constants for plasticity ratio lambda_p = 1 - k1/k2 in (0, 1), with
// `edinburgh_restitution_value` the restitution edinburgh is given (after edinburgh_restitution).
// Throws ConfigError outside (0, 1) or for a restitution LIGGGHTS rejects.
PairCoefficients with_eepa(PairCoefficients c, double plasticity_ratio, double edinburgh_restitution_value);

}  // namespace graincal
