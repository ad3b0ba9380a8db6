// FAKE analytic oedometer: see fake_oedometer.hpp. Test scaffolding, not physics.
#include "support/fake_oedometer.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace graincal::diagnosis {
namespace {

constexpr double kParticleDensity = 759;  // kg/m3 (sunflower seeds, Table 1 of the seeds' paper)
constexpr double kReferenceStress = 1e5;  // Pa, scale of the shape stiffening

double value_or(const ParamValues& values, const std::vector<std::string>& active, const char* effect,
                const char* name, double absent) {
  if (std::find(active.begin(), active.end(), effect) == active.end()) return absent;
  const auto it = values.find(name);
  if (it == values.end()) throw ConfigError(std::string("missing parameter '") + name + "'");
  return it->second;
}

double required(const ParamValues& values, const char* name) {
  const auto it = values.find(name);
  if (it == values.end()) throw ConfigError(std::string("missing parameter '") + name + "'");
  return it->second;
}

}  // namespace

FakeOedometer::FakeOedometer(std::vector<FakeTestSpec> tests, std::size_t loading_points,
                             std::size_t unloading_points, double scatter_fraction)
    : tests_(std::move(tests)),
      loading_points_(loading_points),
      unloading_points_(unloading_points),
      scatter_fraction_(scatter_fraction) {}

std::vector<ParamSpec> FakeOedometer::baseline_parameters() const {
  return {{.name = "shear_modulus", .unit = "Pa", .lower = 2e6, .upper = 2e8, .log_scale = true,
           .description = "particle shear modulus G"},
          {.name = "static_friction", .unit = "1", .lower = 0.1, .upper = 0.9,
           .description = "particle-particle mu_s"},
          {.name = "restitution", .unit = "1", .lower = 0.1, .upper = 0.9,
           .description = "coefficient of restitution c_r"},
          {.name = "rolling_friction", .unit = "1", .lower = 0.0, .upper = 0.3,
           .description = "rolling friction mu_r"}};
}

ParamValues FakeOedometer::nominal() const {
  return {{"shear_modulus", 2e7}, {"static_friction", 0.5}, {"restitution", 0.5}, {"rolling_friction", 0.1}};
}

ParamValues FakeOedometer::reference_truth() {
  return {{"shear_modulus", 1.1e7}, {"static_friction", 0.4}, {"restitution", 0.6}, {"rolling_friction", 0.08}};
}

bool FakeOedometer::implements(const std::string& effect_name) const {
  return effect_name == "contact_plasticity" || effect_name == "wall_friction" ||
         effect_name == "particle_shape" || effect_name == "polydispersity" ||
         effect_name == "packing_density";
}

std::vector<FakeTestSpec> FakeOedometer::default_tests() {
  return {{"d100_785N", 0.1, 0.06, 100, 785, 10},
          {"d100_1570N", 0.1, 0.06, 100, 1570, 10},
          {"d150_785N", 0.15, 0.06, 100, 785, 10}};
}

TestSet FakeOedometer::predict(const ParamValues& v, const std::vector<std::string>& active) const {
  const double g = required(v, "shear_modulus");
  const double mu_s = required(v, "static_friction");
  const double c_r = required(v, "restitution");
  const double mu_r = required(v, "rolling_friction");
  const double lambda_p = value_or(v, active, "contact_plasticity", "plasticity_ratio", 0.0);
  const double wall_ratio = value_or(v, active, "wall_friction", "wall_friction_ratio", 1.0);
  const double alpha = value_or(v, active, "particle_shape", "aspect_ratio", 1.0);
  const double spread = value_or(v, active, "polydispersity", "size_spread", 0.0);
  const double dphi = value_or(v, active, "packing_density", "packing_fraction_shift", 0.0);

  const double phi0 = 0.62 - 0.06 * mu_s - 0.1 * mu_r + 0.12 * spread + dphi;
  const double seating = 0.15 * (0.64 - phi0);
  const double k0 = (1 - std::sin(std::atan(mu_s))) * (1 + 0.15 * (wall_ratio - 1));
  const double mu_w = wall_ratio * mu_s;
  const double g_base = g * (1 + 0.6 * mu_s + 1.2 * mu_r);
  const double hertz_exponent = 2.0 / 3.0 * (1 + 0.4 * spread);
  const double recovery = 0.55 * (1 - 0.5 * mu_s - 0.8 * mu_r) * (1 - lambda_p) / (1 + 1.0 * (alpha - 1));
  const double exponent = 0.55 + 0.3 * c_r;

  TestSet out;
  for (const auto& spec : tests_) {
    const double area = std::numbers::pi * spec.diameter_m * spec.diameter_m / 4;
    const double x = 4 * mu_w * k0 * spec.bed_height_m / spec.diameter_m;
    const double janssen_mean = (1 - std::exp(-x)) / x;
    const double f0 = spec.preload_force_n, fmax = spec.target_force_n, fend = spec.end_force_n;
    const double seat_scale = 0.04 * (fmax - f0);
    auto hertz = [&](double f) {
      const double s = f / area;
      const double g_eff = g_base * (1 + 0.3 * (alpha - 1) * s / kReferenceStress);
      return 1.2 * std::pow(janssen_mean * s / g_eff, hertz_exponent);
    };
    auto loading_strain = [&](double f) {
      return seating * (1 - std::exp(-(f - f0) / seat_scale)) + hertz(f) - hertz(f0);
    };

    TestCurves t;
    t.name = spec.name;
    t.bed_height_m = spec.bed_height_m;
    t.piston_area_m2 = area;
    t.zero_force_n = f0;
    const double peak_strain = loading_strain(fmax);
    const double recovered = recovery * hertz(fmax);
    for (double f : force_grid(f0, fmax, loading_points_)) {
      t.loading.force_n.push_back(f);
      t.loading.displacement_m.push_back(loading_strain(f) * spec.bed_height_m);
    }
    for (double f : force_grid(fmax, fend, unloading_points_)) {
      const double u = std::max(0.0, (f - fend) / (fmax - fend));
      t.unloading.force_n.push_back(f);
      t.unloading.displacement_m.push_back((peak_strain - recovered * (1 - std::pow(u, exponent))) *
                                           spec.bed_height_m);
    }
    const double band = scatter_fraction_ * peak_strain * spec.bed_height_m;
    t.loading.scatter_m.assign(t.loading.size(), band);
    t.unloading.scatter_m.assign(t.unloading.size(), band);
    derive_curve_observables(t);
    t.observables[observable::base_piston_ratio] = std::exp(-x);
    t.observables[observable::lateral_stress_ratio] = k0;
    t.observables[observable::bulk_density] = phi0 * kParticleDensity;
    for (const auto& [name, value] : t.observables) t.observable_scatter[name] = scatter_fraction_ * std::abs(value);
    out.push_back(std::move(t));
  }
  return out;
}

std::vector<TestVariant> FakeOedometer::test_variants() const {
  return {{"second diameter (2x)", 2.0, 1.0}, {"second bed height (half)", 1.0, 0.5}};
}

TestSet FakeOedometer::predict_variant(const TestVariant& variant, const ParamValues& values,
                                       const std::vector<std::string>& active_effects) const {
  std::vector<FakeTestSpec> specs{tests_.front()};  // the first test, as the engine model does
  const double area = variant.diameter_factor * variant.diameter_factor;
  for (auto& spec : specs) {
    spec.diameter_m *= variant.diameter_factor;
    spec.bed_height_m *= variant.bed_height_factor;
    spec.preload_force_n *= area;
    spec.target_force_n *= area;
    spec.end_force_n *= area;
  }
  return FakeOedometer(specs, loading_points_, unloading_points_, scatter_fraction_).predict(values, active_effects);
}

}  // namespace graincal::diagnosis
