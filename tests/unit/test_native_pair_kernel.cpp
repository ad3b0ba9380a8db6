// The batched pair kernel against its definition, the plain pair loop: the same bits for
// forces, torques, histories and the overlap ratio, on any thread count; whole oedometer runs
// that give the same curve with either kernel; and the wall candidate lists, which must
// not miss a contact when the piston comes down from afar.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/eepa.hpp"
#include "native/oedometer.hpp"
#include "native/pair_kernel.hpp"
#include "native/reference_materials.hpp"
#include "native/simulation.hpp"
#include "../common/small_oedometer.hpp"

using namespace graincal;
using namespace graincal::native;

namespace {

// A jumbled box of spheres: many overlap, many are within the skin only, every one moves and
// spins, so that sticking, sliding, rolling and open contacts all occur.
Particles jumbled_particles(unsigned seed, std::size_t count) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> box(0.0, 0.03), radius(0.003, 0.0045), speed(-0.5, 0.5),
      spin(-40.0, 40.0);
  Particles p;
  for (std::size_t i = 0; i < count; ++i) {
    p.add({box(rng), box(rng), box(rng)}, radius(rng), 759);
    p.set_vel(i, {speed(rng), speed(rng), speed(rng)});
    p.set_omega(i, {spin(rng), spin(rng), spin(rng)});
  }
  return p;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

// Sign of zero aside (adding +0 where the plain loop skips an open pair may turn -0 into +0,
// which changes no later sum or product's value): every element equal.
bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (!(a[i] == b[i])) return false;
  return true;
}

// One step of straight motion (x += dt_s vx) with the loads cleared, the same for both copies.
void advance(Particles& plain, Particles& batched, double dt_s) {
  for (auto* p : {&plain, &batched})
    for (std::size_t i = 0; i < p->size(); ++i) {
      p->x[i] += dt_s * p->vx[i];
      p->fx[i] = p->fy[i] = p->fz[i] = p->tx[i] = p->ty[i] = p->tz[i] = 0;
    }
}

// The plain loop's and the batched kernel's step results: the overlap ratio, the forces and
// torques (values), the histories (bits).
::testing::AssertionResult same_step(double plain_ratio, double batched_ratio, const Particles& plain,
                                     const Particles& batched, const NeighborList& plain_list,
                                     const NeighborList& batched_list) {
  if (plain_ratio != batched_ratio) return ::testing::AssertionFailure() << "overlap ratio differs";
  for (const auto field : {&Particles::fx, &Particles::fy, &Particles::fz, &Particles::tx, &Particles::ty,
                           &Particles::tz})
    if (!same_values(plain.*field, batched.*field)) return ::testing::AssertionFailure() << "a force or torque differs";
  for (const auto field : {&NeighborList::shear_x, &NeighborList::shear_y, &NeighborList::shear_z,
                           &NeighborList::plastic_overlap_m, &NeighborList::previous_overlap_m})
    if (!same_bits(plain_list.*field, batched_list.*field)) return ::testing::AssertionFailure() << "a history differs";
  return ::testing::AssertionSuccess();
}

PairCoefficients sunflower_pair(double rolling_friction) {
  const MaterialSet m = sunflower_on_steel();
  PairProperties pair = m.particle_particle;
  pair.rolling_friction = rolling_friction;
  return mix_pair(m.particle, m.particle, pair);
}

}  // namespace

TEST(NativePairKernel, BatchedPassesGiveThePlainLoopsBitsOnAnyThreadCount) {
  // Hertz with and without rolling friction, the EEPA law (its own loop and histories) and
  // Hertz with SJKR cohesion (its own loop).
  PairCoefficients cohesive = sunflower_pair(0.3);
  cohesive.cohesion_energy_density_j_m3 = 2e6;
  const std::vector<PairCoefficients> laws{sunflower_pair(0.0), sunflower_pair(0.3),
                                           with_eepa(sunflower_pair(0.3), 0.4, 0.97), cohesive};
  for (const PairCoefficients& c : laws) {
    for (const int threads : {1, 2, 3}) {
      Particles plain = jumbled_particles(7, 300), batched = plain;
      NeighborList plain_list(0.001), batched_list(0.001);
      plain_list.build(plain);
      batched_list.build(batched);
      PairForceScratch scratch;
      std::size_t touching = 0;
      // Five steps of the same motion: the histories grow, slide and reset as in a run.
      for (int step = 0; step < 5; ++step) {
        advance(plain, batched, 1e-5);
        const double plain_ratio = add_pair_forces_plain(c, 2e-5, plain, plain_list);
        const double batched_ratio = add_pair_forces(c, 2e-5, batched, batched_list, scratch, threads);
        EXPECT_TRUE(same_step(plain_ratio, batched_ratio, plain, batched, plain_list, batched_list))
            << "threads " << threads << " step " << step;
        touching = 0;
        for (double sx : plain_list.shear_x) touching += sx != 0;
      }
      // The case is only a check if it holds contacts and open pairs alike.
      EXPECT_GT(touching, 100u);
      EXPECT_LT(touching, plain_list.partner.size());
      if (c.plastic()) {
        // Some pairs unload (the plastic overlap stays above lambda delta), some load.
        std::size_t unloading = 0;
        for (std::size_t k = 0; k < plain_list.partner.size(); ++k)
          unloading += plain_list.plastic_overlap_m[k] > c.eepa_plastic_overlap_fraction * plain_list.previous_overlap_m[k];
        EXPECT_GT(unloading, 20u);
      }
    }
  }
}

// Grains that move far each step: the contact list (the pair list's entries within the
// contact skin) is rebuilt many times between pair-list rebuilds, pairs enter and leave it,
// and forces, torques and histories stay the plain loop's bits.
TEST(NativePairKernel, TheContactListFollowsMovingGrainsWithThePlainLoopsBits) {
  for (const PairCoefficients& c : {sunflower_pair(0.3), with_eepa(sunflower_pair(0.3), 0.4, 0.97)}) {
    Particles plain = jumbled_particles(11, 300), batched = plain;
    const double skin_m = 0.001;
    NeighborList plain_list(skin_m), batched_list(skin_m);
    PairForceScratch scratch;
    std::size_t pair_list_builds = 0;
    for (int step = 0; step < 60; ++step) {
      // up to 2.5e-5 m a step: past the contact list's allowance (0.45 of a tenth of the
      // skin, 4.5e-5 m) every two steps or so, past the pair list's (5e-4 m) after about 20
      advance(plain, batched, 5e-5);
      if (plain_list.needs_rebuild(plain)) {
        plain_list.build(plain);
        batched_list.build(batched);
        ++pair_list_builds;
      }
      const double plain_ratio = add_pair_forces_plain(c, 2e-5, plain, plain_list);
      const double batched_ratio = add_pair_forces(c, 2e-5, batched, batched_list, scratch);
      ASSERT_TRUE(same_step(plain_ratio, batched_ratio, plain, batched, plain_list, batched_list)) << "step " << step;
    }
    EXPECT_GE(pair_list_builds, 3u);
    EXPECT_GE(scratch.contact_list_builds, 5 * pair_list_builds);
    EXPECT_LT(scratch.owner.size(), batched_list.partner.size());  // it does leave pairs out
  }
}

// One thread only: the thread counts are compared above, and a few-grain run on two threads is
// all synchronisation (90 s instead of 1 s on a busy 2-core machine).
TEST(NativePairKernel, BatchedAndPlainGiveTheSameOedometerCurve) {
  for (const auto& [plasticity, cohesion] : {std::pair{0.0, 0.0}, std::pair{0.3, 0.0}, std::pair{0.0, 2e6}}) {
    Scenario s = test_scenarios::small_oedometer();
    s.contact_plasticity_ratio = plasticity;
    s.cohesion_energy_density_j_m3 = cohesion;
    const SimulationResult plain = run_oedometer(s, {}, {}, {1, true});
    const SimulationResult r = run_oedometer(s, {}, {}, {1, false});
    EXPECT_EQ(r.steps, plain.steps);
    EXPECT_TRUE(same_bits(r.series.piston_force_n, plain.series.piston_force_n));
    EXPECT_TRUE(same_bits(r.series.piston_z_m, plain.series.piston_z_m));
    EXPECT_TRUE(same_bits(r.series.base_force_n, plain.series.base_force_n));
    EXPECT_EQ(r.max_overlap_ratio, plain.max_overlap_ratio);
  }
}

// A sphere rests on the base and the piston falls onto it from 20 skins above, moving 0.1 skin
// per step: the piston's candidate list is rebuilt as it comes (the pair list never is: the
// sphere does not move), and the first force appears at the first step with an overlap.
TEST(NativeWallCandidates, APistonFromAfarTouchesAtTheFirstOverlap) {
  const double skin = 0.001, dt = 1e-5, r = 0.004;
  Simulation sim(dt, skin);
  sim.gravity_z_m_s2 = 0;
  const MaterialSet m = sunflower_on_steel();
  const PairCoefficients wall = mix_pair(m.particle, m.wall, m.particle_wall);
  sim.base = PlaneWall{true, 0.0, 1.0, 0.0, wall};
  sim.piston = PlaneWall{true, 2 * r + 20 * skin, -1.0, -0.1 * skin / dt, wall};
  sim.particles.add({0, 0, r}, r, 759);
  sim.compute_forces();
  const std::size_t builds = sim.neighbors.builds();
  int first_force_step = -1, first_overlap_step = -1;
  for (int step = 1; step <= 300 && first_force_step < 0; ++step) {
    sim.step();
    // The particle is pinned so that only the piston moves.
    sim.particles.set_vel(0, {});
    sim.particles.z[0] = r;
    const double overlap = sim.particles.z[0] + r - sim.piston.z_m;
    if (first_overlap_step < 0 && overlap > 0) first_overlap_step = step;
    if (first_force_step < 0 && -sim.loads().piston_n.z > 0) first_force_step = step;
  }
  EXPECT_GT(first_overlap_step, 150);  // it really came from afar
  EXPECT_EQ(first_force_step, first_overlap_step);
  EXPECT_EQ(sim.neighbors.builds(), builds);
}
