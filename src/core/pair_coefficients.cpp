#include "core/pair_coefficients.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "core/error.hpp"

namespace graincal {

namespace {

void validate(const ElasticMaterial& m) {
  if (!(m.shear_modulus_pa > 0))
    throw ConfigError(fmt::format("material '{}': shear modulus must be > 0", m.name));
  // LIGGGHTS createPoissonsRatio: "0 <= poissonsRatio <= 0.5 required".
  if (!(m.poisson_ratio >= 0 && m.poisson_ratio <= 0.5))
    throw ConfigError(fmt::format("material '{}': need 0 <= poisson ratio <= 0.5", m.name));
}

}  // namespace

PairCoefficients mix_pair(const ElasticMaterial& a, const ElasticMaterial& b,
                          const PairProperties& pair) {
  validate(a);
  validate(b);
  // LIGGGHTS createCoeffRest: "0.05 < coefficientRestitution <= 1 required".
  if (!(pair.restitution > 0.05 && pair.restitution <= 1))
    throw ConfigError(fmt::format("restitution {} outside (0.05, 1]", pair.restitution));
  if (!(pair.static_friction >= 0) || !(pair.rolling_friction >= 0))
    throw ConfigError("friction coefficients must be >= 0");

  const double ya = a.youngs_modulus_pa(), yb = b.youngs_modulus_pa();
  const double va = a.poisson_ratio, vb = b.poisson_ratio;
  PairCoefficients c;
  // createYeff: 1/E* = (1 - v_i^2)/Y_i + (1 - v_j^2)/Y_j
  c.youngs_eff_pa = 1.0 / ((1 - va * va) / ya + (1 - vb * vb) / yb);
  // createGeff: 1/G* = 2(2 - v_i)(1 + v_i)/Y_i + 2(2 - v_j)(1 + v_j)/Y_j  (= (2-v)/G summed)
  c.shear_eff_pa = 1.0 / (2 * (2 - va) * (1 + va) / ya + 2 * (2 - vb) * (1 + vb) / yb);
  // createBetaEff: beta = ln(e) / sqrt(ln(e)^2 + pi^2)
  const double log_e = std::log(pair.restitution);
  c.beta = log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
  const double sqrt_five_over_six = std::sqrt(5.0 / 6.0);
  c.normal_damping_factor = -2.0 * sqrt_five_over_six * c.beta * std::sqrt(2.0 * c.youngs_eff_pa);
  c.tangential_damping_factor = -2.0 * sqrt_five_over_six * c.beta * std::sqrt(8.0 * c.shear_eff_pa);
  c.friction = pair.static_friction;
  c.rolling_friction = pair.rolling_friction;
  return c;
}

PairCoefficients linear_pair(const LinearSpringProperties& p) {
  if (!(p.normal_stiffness_n_per_m > 0) || !(p.tangential_stiffness_n_per_m > 0))
    throw ConfigError("linear contact: k_n and k_t must be > 0");
  if (!(p.restitution > 0.05 && p.restitution <= 1))
    throw ConfigError(fmt::format("restitution {} outside (0.05, 1]", p.restitution));
  if (!(p.friction >= 0)) throw ConfigError("friction coefficients must be >= 0");
  if (!(p.reference_meff_kg > 0)) throw ConfigError("linear contact: the reference effective mass must be > 0");
  PairCoefficients c;
  c.linear_normal_stiffness_n_per_m = p.normal_stiffness_n_per_m;
  c.linear_tangential_stiffness_n_per_m = p.tangential_stiffness_n_per_m;
  // The damped linear oscillator m* x'' + m* gamma x' + k x = 0 rebounds with
  // e = exp(-pi zeta / sqrt(1 - zeta^2)), zeta = gamma / (2 sqrt(k / m*)); so
  // zeta = -ln e / sqrt(pi^2 + ln^2 e) (the beta of createBetaEff with its sign turned).
  const double log_e = std::log(p.restitution);
  const double zeta = -log_e / std::sqrt(log_e * log_e + std::numbers::pi * std::numbers::pi);
  c.linear_normal_damping_per_s = 2 * zeta * std::sqrt(p.normal_stiffness_n_per_m / p.reference_meff_kg);
  c.linear_tangential_damping_per_s = c.linear_normal_damping_per_s;
  c.friction = p.friction;
  return c;
}

}  // namespace graincal
