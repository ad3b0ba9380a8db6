#pragma once
// The ceiling of the native step on this CPU: the contact law alone (pass 1 of the pair
// kernel), timed in a tight loop on the pair list of a real packing (in cache, as in a run),
// as pair evaluations per second and as the particle-steps per second a step would reach if
// it did nothing else.
#include <chrono>
#include <cstdio>
#include <vector>

#include "native/oedometer.hpp"
#include "native/pair_kernel.hpp"
#include "native/reference_materials.hpp"

namespace graincal::bench {

struct ContactLawCeiling {
  double evaluations_per_s = 0;
  double entries_per_particle = 0;            // of the contact list, which pass 1 runs on
  double pair_list_entries_per_particle = 0;  // of the pair list (skin) it is drawn from
  double particle_steps_per_s = 0;  // evaluations_per_s / entries_per_particle
};

// skin_m: the run's (native::kNativeSkinRadiusFraction x the smallest radius).
inline ContactLawCeiling measure_contact_law_ceiling(const Scenario& s, const std::vector<native::Sphere>& packing,
                                                     double skin_m, double seconds = 2.0) {
  native::Particles p;
  for (const native::Sphere& sphere : packing)
    p.add({sphere.x_m, sphere.y_m, sphere.z_m}, sphere.radius_m, s.material.particle.density_kg_m3);
  native::NeighborList list(skin_m);
  list.build(p);
  native::PairForceScratch scratch;
  const PairCoefficients c = mix_pair(s.material.particle, s.material.particle, s.material.particle_particle);
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0, evaluations = 0;
  while (elapsed < seconds) {
    for (int k = 0; k < 100; ++k) native::evaluate_contact_law(c, 2e-5, p, list, scratch);
    evaluations += 100.0 * static_cast<double>(scratch.owner.size());
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  ContactLawCeiling out;
  out.evaluations_per_s = evaluations / elapsed;
  out.entries_per_particle = static_cast<double>(scratch.owner.size()) / static_cast<double>(p.size());
  out.pair_list_entries_per_particle = static_cast<double>(list.partner.size()) / static_cast<double>(p.size());
  out.particle_steps_per_s = out.evaluations_per_s / out.entries_per_particle;
  return out;
}

inline void print_contact_law_ceiling(const ContactLawCeiling& c, double best_rate) {
  std::printf("contact law alone (pass 1 in a tight loop, one core): %.3g pair evaluations/s, %.2f contact-list "
              "entries per particle (pair list %.2f) -> ceiling %.3g particle-steps/s\n",
              c.evaluations_per_s, c.entries_per_particle, c.pair_list_entries_per_particle, c.particle_steps_per_s);
  std::printf("ratio best native step / ceiling: %.3f\n", best_rate / c.particle_steps_per_s);
}

}  // namespace graincal::bench
