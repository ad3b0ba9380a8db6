#include "core/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace graincal {

double SizeDistribution::mean_radius_m() const {
  double weighted = 0, total = 0;
  for (std::size_t i = 0; i < radius_m.size(); ++i) {
    weighted += radius_m[i] * mass_fraction[i];
    total += mass_fraction[i];
  }
  return total > 0 ? weighted / total : 0;
}

double SizeDistribution::min_radius_m() const {
  return radius_m.empty() ? 0 : *std::min_element(radius_m.begin(), radius_m.end());
}

double SizeDistribution::max_radius_m() const {
  return radius_m.empty() ? 0 : *std::max_element(radius_m.begin(), radius_m.end());
}

double rayleigh_time_s(const ElasticMaterial& particle, double radius_m) {
  return std::numbers::pi * radius_m * std::sqrt(particle.density_kg_m3 / particle.shear_modulus_pa) /
         (0.1631 * particle.poisson_ratio + 0.8766);
}

double Oedometer::narrowest_width_m() const { return is_chamber() ? std::min(chamber.width_m, chamber.thickness_m) : diameter_m; }

double clump_volume_factor(double aspect_ratio) {
  const double a = aspect_ratio;
  return 4 * std::numbers::pi - std::numbers::pi / 6 * (3 + a) * (3 - a) * (3 - a);
}

double SizeDistribution::member_radius_factor() const {
  if (!clumps()) return 1.0;
  // Same volume as the sphere of radius R: r^3 clump_volume_factor = 4/3 pi R^3.
  return std::cbrt(4.0 / 3.0 * std::numbers::pi / clump_volume_factor(clump_aspect_ratio));
}

namespace {

// A neighbour can touch all three members of a near-spherical clump at once: three contacts in
// parallel on one body, sqrt(3) times the contact frequency (docs/decisions/0004-liggghts-contact-laws-and-clumps.md).
double clump_contact_factor(const SizeDistribution& sizes) { return sizes.clumps() ? 1 / std::sqrt(3.0) : 1.0; }

}  // namespace

double timestep_s(const Scenario& scenario) {
  return scenario.numerics.timestep_rayleigh_fraction * clump_contact_factor(scenario.sizes) *
         rayleigh_time_s(scenario.material.particle, scenario.sizes.min_contact_radius_m());
}

double fill_timestep_s(const Scenario& scenario) {
  return scenario.numerics.timestep_rayleigh_fraction * clump_contact_factor(scenario.sizes) *
         rayleigh_time_s(scenario.fill_material.particle, scenario.sizes.min_contact_radius_m());
}

double release_speed_m_s(const FillSettings& fill) {
  constexpr double gravity_m_s2 = 9.81;  // both engines' gravity
  return std::sqrt(2 * gravity_m_s2 * fill.pour_drop_height_m);
}

}  // namespace graincal
