#include "core/eepa.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace graincal {

namespace {
constexpr double kPi = std::numbers::pi;
}

double edinburgh_restitution(double restitution, double reference_overlap_m) {
  if (restitution >= 1 || restitution <= 0) return restitution;
  const double beta = std::log(restitution) / std::sqrt(std::log(restitution) * std::log(restitution) + kPi * kPi);
  // Hertz: gamma = 2 sqrt(5/6) |beta| sqrt(m Sn), Sn = 2 Y sqrt(R delta); edinburgh:
  // gamma = 2 |beta'| sqrt(m kn), kn = 4/3 Y sqrt(R): equal at delta when
  // |beta'| = sqrt(5/6) |beta| sqrt(1.5 sqrt(delta)) (delta in metres: the SI number LIGGGHTS uses).
  const double b = std::min(0.999, std::sqrt(5.0 / 6.0) * std::abs(beta) * std::sqrt(1.5 * std::sqrt(reference_overlap_m)));
  return std::exp(-b * kPi / std::sqrt(1 - b * b));
}

double edinburgh_rolling_friction(double rolling_friction, double reference_overlap_m) {
  return rolling_friction * std::sqrt(reference_overlap_m);
}

PairProperties edinburgh_pair_properties(const PairProperties& material, double reference_overlap_m) {
  PairProperties p = material;
  p.restitution = edinburgh_restitution(material.restitution, reference_overlap_m);
  p.rolling_friction = edinburgh_rolling_friction(material.rolling_friction, reference_overlap_m);
  return p;
}

PairCoefficients with_eepa(PairCoefficients c, double plasticity_ratio, double edinburgh_restitution_value) {
  if (!(plasticity_ratio > 0 && plasticity_ratio < 1))
    throw ConfigError(fmt::format("contact_plasticity_ratio {} must be in (0, 1)", plasticity_ratio));
  const double e = edinburgh_restitution_value;
  // LIGGGHTS createCoeffRest: "0.05 < coefficientRestitution <= 1 required".
  if (!(e > 0.05 && e <= 1)) throw ConfigError(fmt::format("restitution {} outside (0.05, 1]", e));
  // UnloadingStiffness kn2k1 = k2/k1 = 1 / (1 - lambda_p).
  c.eepa_unloading_stiffness_ratio = 1 / (1 - plasticity_ratio);
  // edinburgh: lambda = (1 - k1/k2)^(1/dex), dex = 1.5; the plastic overlap is lambda delta_max.
  c.eepa_plastic_overlap_fraction = std::pow(1 - 1 / c.eepa_unloading_stiffness_ratio, 1 / 1.5);
  // gamma_n = gamma_t = sqrt(4 m* kn / (1 + (pi / ln e)^2)) = factor sqrt(m* kn); e = 1: no damping.
  const double log_e = std::log(e);
  c.eepa_damping_factor = log_e == 0 ? 0.0 : std::sqrt(4.0 / (1.0 + (kPi / log_e) * (kPi / log_e)));
  return c;
}

}  // namespace graincal
