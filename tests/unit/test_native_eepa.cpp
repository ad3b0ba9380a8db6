// The native EEPA contact law (native/normal_edinburgh.hpp) against its definition (Thakur et
// al., Granular Matter 16:383-400, 2014, with no adhesion and exponents 1.5): Hertz on loading,
// k2 (delta^1.5 - delta_p^1.5) on unloading, zero below the plastic overlap, and reloading from
// where the force vanished; and the rolling-friction conversion that gives CDT the contact
// force's torque at the reference overlap. The impact cases in tests/golden/impact/eepa_*.toml
// check the law against LIGGGHTS.
#include <gtest/gtest.h>

#include <cmath>

#include <fmt/format.h>

#include "core/eepa.hpp"
#include "core/error.hpp"
#include "native/contact.hpp"
#include "native/engine.hpp"
#include "native/reference_materials.hpp"

using namespace graincal;
using namespace graincal::native;

namespace {

constexpr double kRadius = 0.004, kMass = 2e-4;

PairCoefficients sunflower_eepa(double plasticity_ratio, double restitution = 1.0) {
  const MaterialSet m = sunflower_on_steel();
  return with_eepa(mix_pair(m.particle, m.particle, m.particle_particle), plasticity_ratio, restitution);
}

// The elastic force at rest (vn = 0) after an overlap history.
double force_after(const PairCoefficients& c, const std::vector<double>& overlaps_m, NormalHistory& h) {
  double f = 0;
  for (double d : overlaps_m) f = edinburgh_normal(c, d, kRadius, kMass, 0.0, h).fn_n;
  return f;
}

}  // namespace

TEST(NativeEepa, LoadsAsHertzUnloadsStifferAndEndsAtThePlasticOverlap) {
  const double lambda_p = 0.4;
  const PairCoefficients c = sunflower_eepa(lambda_p);
  const double k1 = 4.0 / 3.0 * c.youngs_eff_pa * std::sqrt(kRadius), k2 = k1 / (1 - lambda_p);
  const double d_max = 4e-5;
  NormalHistory h;
  // Loading: Hertz, as the elastic law gives it (1e-12: the same formula in other operations).
  for (double d : {1e-5, 2e-5, d_max}) {
    const double f = edinburgh_normal(c, d, kRadius, kMass, 0.0, h).fn_n;
    EXPECT_NEAR(f / (k1 * std::pow(d, 1.5)), 1.0, 1e-12) << d;
    EXPECT_NEAR(f / (hertz_normal(c, d, kRadius, kMass, 0.0).kn_n_per_m * d), 1.0, 1e-12) << d;
  }
  // Unloading: k2 (delta^1.5 - delta_p^1.5) with delta_p^1.5 = (1 - k1/k2) delta_max^1.5.
  const double dp15 = lambda_p * std::pow(d_max, 1.5);
  const double d_half = 3e-5;
  const double f_half = edinburgh_normal(c, d_half, kRadius, kMass, 0.0, h).fn_n;
  EXPECT_NEAR(f_half / (k2 * (std::pow(d_half, 1.5) - dp15)), 1.0, 1e-12);
  // Zero at and below the plastic overlap delta_p = lambda_p^(2/3) delta_max.
  const double d_p = std::pow(lambda_p, 2.0 / 3.0) * d_max;
  EXPECT_NEAR(d_p, c.eepa_plastic_overlap_fraction * d_max, 1e-18);
  EXPECT_EQ(edinburgh_normal(c, 0.99 * d_p, kRadius, kMass, 0.0, h).fn_n, 0.0);
  EXPECT_EQ(edinburgh_normal(c, 0.9 * d_p, kRadius, kMass, 0.0, h).fn_n, 0.0);
  // Reloading from below delta_p: the force grows from the previous overlap with stiffness k2.
  const double d_back = 0.95 * d_p;
  const double f_back = edinburgh_normal(c, d_back, kRadius, kMass, 0.0, h).fn_n;
  EXPECT_NEAR(f_back / (k2 * (std::pow(d_back, 1.5) - std::pow(0.9 * d_p, 1.5))), 1.0, 1e-9);
  // Reloading past the old maximum joins the Hertz curve again.
  EXPECT_NEAR(force_after(c, {2 * d_max, 3 * d_max}, h) / (k1 * std::pow(3 * d_max, 1.5)), 1.0, 1e-12);
}

TEST(NativeEepa, DampingIsEdinburghsAndTheTotalForceNeverPulls) {
  const PairCoefficients c = sunflower_eepa(0.4, 0.5);
  const double kn = 4.0 / 3.0 * c.youngs_eff_pa * std::sqrt(kRadius);
  const double pi = std::acos(-1.0);
  // gamma = sqrt(4 m kn / (1 + (pi / ln e)^2))
  const double gamma = std::sqrt(4 * kMass * kn / (1 + std::pow(pi / std::log(0.5), 2)));
  NormalHistory h;
  const NormalForce approach = edinburgh_normal(c, 2e-5, kRadius, kMass, -0.1, h);
  EXPECT_NEAR(approach.fn_n, kn * std::pow(2e-5, 1.5) + gamma * 0.1, 1e-12 * approach.fn_n);
  EXPECT_NEAR(approach.gammat_kg_s / gamma, 1.0, 1e-12);  // tangential_damping on: gamma_t = gamma_n
  // Separating fast: the damping exceeds the spring; limitForce keeps Fn at zero.
  EXPECT_EQ(edinburgh_normal(c, 1.9e-5, kRadius, kMass, 10.0, h).fn_n, 0.0);
}

TEST(NativeEepa, ConvertedRollingFrictionGivesTheContactForcesTorqueAtTheReferenceOverlap) {
  const MaterialSet m = sunflower_on_steel();
  PairProperties pair = m.particle_particle;
  pair.rolling_friction = 0.05;
  const double d_ref = kEepaReferenceOverlapRatio * kRadius;
  const PairProperties converted = edinburgh_pair_properties(pair, d_ref);
  EXPECT_EQ(converted.static_friction, pair.static_friction);
  EXPECT_DOUBLE_EQ(converted.restitution, edinburgh_restitution(pair.restitution, d_ref));
  const PairCoefficients c = with_eepa(mix_pair(m.particle, m.particle, converted), 0.3, converted.restitution);
  NormalHistory h;
  const NormalForce f = edinburgh_normal(c, d_ref, kRadius, kMass, 0.0, h);
  const Vec3 torque = cdt_rolling_torque(c.rolling_friction, f.kn_n_per_m, d_ref, kRadius, {0, 0, 1}, {0, 10, 0});
  // |torque| = mu_r F R with F = k1 delta_ref^1.5, the contact force (1e-12: rounding).
  EXPECT_NEAR(norm(torque) / (0.05 * f.fn_n * kRadius), 1.0, 1e-12);
  // At four times the reference overlap the conversion is off by sqrt(4) = 2, not by 1/sqrt(delta).
  NormalHistory h4;
  const NormalForce f4 = edinburgh_normal(c, 4 * d_ref, kRadius, kMass, 0.0, h4);
  const Vec3 t4 = cdt_rolling_torque(c.rolling_friction, f4.kn_n_per_m, 4 * d_ref, kRadius, {0, 0, 1}, {0, 10, 0});
  EXPECT_NEAR(norm(t4) / (0.05 * f4.fn_n * kRadius), 0.5, 1e-12);
}

TEST(NativeEepa, RejectsRatiosOutsideTheOpenUnitInterval) {
  for (double bad : {0.0, 1.0, -0.1, 1.5}) {
    try {
      sunflower_eepa(bad);
      FAIL() << bad;
    } catch (const ConfigError& e) {
      EXPECT_EQ(std::string(e.what()), fmt::format("contact_plasticity_ratio {} must be in (0, 1)", bad));
    }
  }
}

TEST(NativeEepa, TheNativeEngineRunsPlasticAndCohesiveContactsAndClumps) {
  const NativeEngine engine;
  EXPECT_TRUE(engine.supports(EngineCapability::plastic_contacts));
  EXPECT_TRUE(engine.supports(EngineCapability::cohesion));
  EXPECT_TRUE(engine.supports(EngineCapability::multisphere_clumps));  // native/rigid_bodies.hpp
}
