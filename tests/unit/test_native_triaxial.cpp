// The triaxial micro-macro test (native/triaxial.hpp, analysis/micromacro.hpp) against physics:
// the linear spring's rebound against the damped oscillator, a moving wall that meets a grain
// beyond its pair list's reach, a simple cubic lattice's modulus against springs in series, a
// random CI-scale specimen's wall stress against its Love-Weber contact stress, and the Voigt
// and best-fit formulas against an independent average over contact directions.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "analysis/micromacro.hpp"
#include "core/error.hpp"
#include "core/pair_coefficients.hpp"
#include "native/simulation.hpp"
#include "native/triaxial.hpp"
#include "io/micromacro_job.hpp"
#include "study/micromacro_study.hpp"
#include "../common/expect_config_error.hpp"
#include "../common/triaxial_specimens.hpp"

using namespace graincal;
using namespace graincal::native;
using graincal::test_support::expect_config_error;

namespace {

namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;
const fs::path kSource = GRAINCAL_SOURCE_DIR;

TriaxialTest ci_test(double stiffness_ratio) { return test_support::ci_triaxial_test(stiffness_ratio); }

double sphere_mass(double r, double density) { return density * 4.0 / 3.0 * pi * r * r * r; }

TEST(NativeLinearContact, AHeadOnImpactReboundsAndLastsAsTheDampedOscillator) {
  // Two equal grains, k_n = 1e4 N/m, e = 0.5 asked for at their m* = m/2: m* x'' + m* gamma x'
  // + k x = 0 rebounds at e exactly and lasts pi / (w0 sqrt(1 - zeta^2)), w0 = sqrt(k / m*).
  const double r = 1e-3, density = 2650, kn = 1e4, e = 0.5, v0 = 0.1;
  const double m = sphere_mass(r, density), meff = 0.5 * m;
  const double zeta = -std::log(e) / std::sqrt(pi * pi + std::log(e) * std::log(e));
  const double duration = pi / (std::sqrt(kn / meff) * std::sqrt(1 - zeta * zeta));
  Simulation sim(duration / 4000, 0.4 * r);
  sim.gravity_z_m_s2 = 0;
  sim.particle_particle = linear_pair({kn, 0.5 * kn, e, 0.5, meff});
  sim.particles.add({-r - 1e-6, 0, 0}, r, density);
  sim.particles.add({r + 1e-6, 0, 0}, r, density);
  sim.particles.set_vel(0, {0.5 * v0, 0, 0});
  sim.particles.set_vel(1, {-0.5 * v0, 0, 0});
  sim.compute_forces();
  double first = -1, last = -1;
  for (int k = 0; k < 20000; ++k) {
    sim.step();
    const bool touching = sim.particles.x[1] - sim.particles.x[0] < 2 * r;
    if (touching && first < 0) first = sim.time_s();
    if (!touching && first >= 0) {
      last = sim.time_s();
      break;
    }
  }
  const double rebound = (sim.particles.vx[1] - sim.particles.vx[0]) / v0;
  fmt::print("linear impact: e {:.6f} against {}, duration {:.6g} s against {:.6g} s\n", rebound, e, last - first, duration);
  // Velocity Verlet with the damping read from the half-step velocity: first order in dt, at
  // dt = duration / 4000 a few 1e-4; the duration is resolved to a step or two.
  EXPECT_NEAR(rebound, e, 1e-3);
  EXPECT_NEAR(last - first, duration, 2.5 * sim.dt_s);
  // Momentum is kept (equal and opposite pair forces).
  EXPECT_NEAR(sim.particles.vx[0] + sim.particles.vx[1], 0, 1e-15);
  expect_config_error([] { linear_pair({0, 1, 0.5, 0.5, 1}); }, "linear contact: k_n and k_t must be > 0");
  expect_config_error([] { linear_pair({1, 1, 0.01, 0.5, 1}); }, "restitution 0.01 outside (0.05, 1]");
}

TEST(NativeTriaxial, AMovingWallMeetsAGrainBeyondThePairListsReach) {
  // The wall starts 9 mm (22 skins) from a grain at rest and moves in at 0.05 m/s: its grains
  // are collected again every half skin it moves, so it meets the grain and throws it off at
  // (1 + e) times its speed (the rebound in the wall's frame, e asked for at m* = m).
  const double r = 1e-3, density = 2650, v = 0.05, e = 0.5;
  const double m = sphere_mass(r, density);
  Simulation sim(2e-6, 0.4 * r);
  sim.gravity_z_m_s2 = 0;
  sim.particle_particle = linear_pair({1e4, 5e3, e, 0.5, 0.5 * m});
  sim.vertical_walls = {VerticalWall{1, 0, -0.010, -1e30, linear_pair({1e4, 5e3, e, 0, m}), v}};
  sim.particles.add({0, 0, 0}, r, density);
  sim.compute_forces();
  while (sim.time_s() < 0.3) sim.step();
  fmt::print("moving wall: grain at {:.4g} m/s, wall at {:.4g} m/s\n", sim.particles.vx[0], v);
  EXPECT_NEAR(sim.particles.vx[0] / (v * (1 + e)), 1, 2e-3);
  EXPECT_NEAR(sim.vertical_walls[0].offset_m, -0.010 + v * sim.time_s(), 1e-9);
}

TEST(MicroMacroFormulas, VoigtIsTheAverageOfAffineContactsOverAllDirections) {
  // Uniform strain on an isotropic fabric: C_ijkl = (N l^2 / V) < (k_n - k_t) n_i n_j n_k n_l +
  // k_t delta_ik n_j n_l >, l = 2r, averaged here over 20000 Fibonacci-sphere directions and
  // inverted for E = 1 / S_11 and nu = -S_12 / S_11.
  const double n_contacts = 1200, volume = 2e-6, r = 1e-3, kn = 3e4;
  for (double ratio : {0.1, 0.5, 1.0}) {
    const double kt = ratio * kn;
    double c[3][3][3][3] = {};
    const int directions = 20000;
    for (int q = 0; q < directions; ++q) {
      const double z = 1 - (2.0 * q + 1) / directions, rho = std::sqrt(1 - z * z), phi = q * pi * (3 - std::sqrt(5.0));
      const double n[3] = {rho * std::cos(phi), rho * std::sin(phi), z};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          for (int k = 0; k < 3; ++k)
            for (int l = 0; l < 3; ++l)
              c[i][j][k][l] += ((kn - kt) * n[i] * n[j] * n[k] * n[l] + kt * (i == k) * n[j] * n[l]) / directions;
    }
    const double scale = n_contacts * 4 * r * r / volume;
    const int pairs[6][2] = {{0, 0}, {1, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}};
    Eigen::Matrix<double, 6, 6> stiffness;
    for (int a = 0; a < 6; ++a)
      for (int b = 0; b < 6; ++b) {
        const int i = pairs[a][0], j = pairs[a][1], k = pairs[b][0], l = pairs[b][1];
        // Symmetrised over (i, j) and (k, l); against the engineering shear strain 2 eps_kl the
        // two orders of (k, l) add up to exactly this.
        stiffness(a, b) = scale * 0.25 * (c[i][j][k][l] + c[i][j][l][k] + c[j][i][k][l] + c[j][i][l][k]);
      }
    const Eigen::Matrix<double, 6, 6> compliance = stiffness.inverse();
    const ElasticConstants voigt = voigt_estimate(n_contacts, volume, r, kn, kt);
    EXPECT_NEAR(1 / compliance(0, 0) / voigt.youngs_modulus_pa, 1, 1e-4) << ratio;
    EXPECT_NEAR(-compliance(0, 1) / compliance(0, 0), voigt.poisson_ratio, 1e-4) << ratio;
  }
  // Best fit by hand (Table 1 with its k_n): N = 1000, V = 1e-6 m^3, r = 1 mm, k_n = 1e4, k_t =
  // 5e3 N/m: E = 20 N r^2 k_n / 3V x k_t / (2 k_n + 3 k_t) = 9.5238e6 Pa, nu = 5e3 / 3.5e4.
  const ElasticConstants best = best_fit_estimate(1000, 1e-6, 1e-3, 1e4, 5e3);
  EXPECT_NEAR(best.youngs_modulus_pa, 200.0 / 3e-6 / 7, 1e-6);
  EXPECT_NEAR(best.poisson_ratio, 1.0 / 7, 1e-15);
  // At k_t = k_n both hypotheses give E = 4 N r^2 k_n / 3V and nu = 0.
  const ElasticConstants v1 = voigt_estimate(1000, 1e-6, 1e-3, 1e4, 1e4), b1 = best_fit_estimate(1000, 1e-6, 1e-3, 1e4, 1e4);
  EXPECT_NEAR(v1.youngs_modulus_pa / b1.youngs_modulus_pa, 1, 1e-15);
  EXPECT_EQ(b1.poisson_ratio, 0);
}

TEST(NativeTriaxial, ASimpleCubicLatticeHasTheModulusOfItsSpringColumns) {
  // tests/common/triaxial_specimens.hpp: springs in series, in closed form.
  const int n = 4;
  const TriaxialTest t = test_support::lattice_test(n);
  const TriaxialPacking start = test_support::lattice(t, n);
  const TriaxialResult result = run_triaxial(t, {}, {}, &start);
  const TriaxialState& iso = result.isotropic;
  const double scale = contact_strain_scale(t);
  const InitialSlopes slopes = initial_slopes(result.loading, t.protocol.strain_window_start * scale, t.protocol.strain_window * scale);
  const ElasticConstants expected = test_support::lattice_constants(t, n, iso.volume_m3);
  fmt::print("lattice: E {:.6g} Pa against {:.6g} Pa, nu {:.5f} against {:.5f}, {} points, steps {} + {}\n", slopes.youngs_modulus_pa,
             expected.youngs_modulus_pa, slopes.poisson_ratio, expected.poisson_ratio, slopes.points, result.compaction_steps,
             result.loading_steps);
  EXPECT_EQ(iso.contacts, static_cast<std::size_t>(3 * n * n * (n - 1)));
  // Measured 1e-4 and 2e-4 off at 100 and 400 wall crossings (the rate's share); what is left is
  // second order in the contact strain (2 %): 1e-3 and 0.002 hold it with room.
  EXPECT_NEAR(slopes.youngs_modulus_pa / expected.youngs_modulus_pa, 1, 1e-3);
  EXPECT_NEAR(slopes.poisson_ratio, expected.poisson_ratio, 0.002);
}

TEST(NativeTriaxial, ARandomSpecimenCarriesTheWallStressThroughItsContacts) {
  std::vector<InitialSlopes> moduli;
  for (double ratio : {0.2, 1.0}) {
    const TriaxialTest t = ci_test(ratio);
    const TriaxialResult result = run_triaxial(t, {}, [](const std::string& s) { fmt::print("  {}\n", s); });
    const TriaxialState& iso = result.isotropic;
    const InitialSlopes slopes = initial_slopes(result.loading, t.protocol.strain_window_start * contact_strain_scale(t), t.protocol.strain_window * contact_strain_scale(t));
    const ElasticConstants voigt = voigt_estimate(static_cast<double>(iso.contacts), iso.volume_m3, iso.mean_radius_m,
                                                  t.contact.normal_stiffness_n_per_m, t.contact.tangential_stiffness_n_per_m());
    const ElasticConstants best = best_fit_estimate(static_cast<double>(iso.contacts), iso.volume_m3, iso.mean_radius_m,
                                                    t.contact.normal_stiffness_n_per_m, t.contact.tangential_stiffness_n_per_m());
    fmt::print("ratio {}: phi {:.4f} Z {:.3f}, walls {:.5g} {:.5g} {:.5g}, contacts {:.5g} {:.5g} {:.5g}; E {:.4g} (Voigt {:.4g}, best {:.4g}), nu {:.3f} ({:.3f}, {:.3f}); {} points; steps {} + {}, {:.1f} s\n",
               ratio, iso.solid_fraction, iso.coordination, iso.wall_stress_pa[0], iso.wall_stress_pa[1], iso.wall_stress_pa[2],
               iso.contact_stress_pa[0], iso.contact_stress_pa[1], iso.contact_stress_pa[2], slopes.youngs_modulus_pa,
               voigt.youngs_modulus_pa, best.youngs_modulus_pa, slopes.poisson_ratio, voigt.poisson_ratio, best.poisson_ratio,
               slopes.points, result.compaction_steps, result.loading_steps, result.wall_time_s);
    // At rest both are the same stress; the grains' unbalanced forces (below 2e-3 of p (2r)^2
    // each, about 300 of them in a 13 mm box) leave up to about 1.4 % between them.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(iso.contact_stress_pa[k] / iso.wall_stress_pa[k], 1, 0.02);
    // Each wall within the servo's tolerance of the pressure at the isotropic state.
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(iso.wall_stress_pa[k] / t.protocol.confining_pressure_pa, 1, t.numerics.stress_tolerance);
    moduli.push_back(slopes);
  }
  // Stiffer tangential springs stiffen the assembly and make it expand less: both formulas'
  // trend (E up, nu down from k_t / k_n = 0.2 to 1), measured 1.47 -> 2.68 MPa and 0.27 -> 0.13.
  EXPECT_GT(moduli[1].youngs_modulus_pa, 1.3 * moduli[0].youngs_modulus_pa);
  EXPECT_LT(moduli[1].poisson_ratio, moduli[0].poisson_ratio - 0.05);
}

TEST(MicroMacroStudy, ResumesWithoutRerunningFinishedCases) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("graincal_micromacro_resume_{}", ::getpid());
  fs::remove_all(dir);
  MicroMacroJob job;
  job.name = "resume";
  job.run_dir = dir;
  job.base = ci_test(0.5);
  job.base.specimen.particle_count = 120;
  job.normal_stiffnesses_n_per_m = {9e3};
  job.stiffness_ratios = {0.3, 1.0};
  const MicroMacroStudy first = run_micromacro_study(job);
  EXPECT_EQ(first.simulated, 2u);
  EXPECT_EQ(first.failed, 0u);
  const MicroMacroStudy again = run_micromacro_study(job);
  EXPECT_EQ(again.simulated, 0u);
  EXPECT_EQ(again.reused, 2u);
  EXPECT_EQ(again.cases[1].measured.youngs_modulus_pa, first.cases[1].measured.youngs_modulus_pa);
  // A case killed before it wrote its result is run again, and only it, to the same bits.
  fs::remove(first.cases[0].run.folder / "result.json");
  const MicroMacroStudy resumed = run_micromacro_study(job);
  EXPECT_EQ(resumed.simulated, 1u);
  EXPECT_EQ(resumed.reused, 1u);
  EXPECT_EQ(resumed.cases[0].measured.youngs_modulus_pa, first.cases[0].measured.youngs_modulus_pa);
  // The RMS deviation is that of the cases' own numbers.
  const MicroMacroDeviation& all = resumed.deviations.back();
  double sum = 0;
  for (const MicroMacroCase& c : resumed.cases)
    sum += std::pow(c.dimensionless(c.measured.youngs_modulus_pa) - c.dimensionless(c.voigt.youngs_modulus_pa), 2);
  EXPECT_NEAR(all.voigt_modulus, std::sqrt(sum / 2), 1e-15);
  fs::remove_all(dir);
}

TEST(MicroMacroJob, TheBundledJobReadsAndBadFieldsAreNamed) {
  const MicroMacroJob job = load_micromacro_job(kSource / "data" / "examples" / "micromacro" / "job.toml");
  EXPECT_EQ(job.normal_stiffnesses_n_per_m, (std::vector<double>{9e3, 34e3}));
  EXPECT_EQ(job.stiffness_ratios.size(), 10u);
  EXPECT_EQ(job.base.specimen.particle_count, 5500u);
  EXPECT_DOUBLE_EQ(job.base.protocol.confining_pressure_pa, 100e3);
  const fs::path bad = fs::temp_directory_path() / fmt::format("graincal_micromacro_bad_{}.toml", ::getpid());
  const auto write = [&](const std::string& contact, const std::string& protocol) {
    std::ofstream(bad) << fmt::format("name = \"bad\"\n[contact]\n{}\n[protocol]\n{}\n", contact, protocol);
  };
  write("stiffness_ratios = [0.5, 0.5]", "");
  expect_config_error([&] { load_micromacro_job(bad); }, bad.string() + ":3: field 'contact.stiffness_ratios': a value is listed twice");
  write("normal_stiffnesses_n_m = [\"9 N/mm\", 0]", "");
  expect_config_error([&] { load_micromacro_job(bad); },
                      bad.string() + ":3: field 'contact.normal_stiffnesses_n_m': 0 is outside [1e-06, 1000000000000]");
  write("", "strain_window_start = 0.2\nstrain_window = 0.1");
  expect_config_error([&] { load_micromacro_job(bad); },
                      bad.string() + ":6: field 'protocol.strain_window': must be above strain_window_start");
  write("restitution = 0.01", "");
  expect_config_error([&] { load_micromacro_job(bad); }, bad.string() + ":3: field 'contact.restitution': must be in (0.05, 1], got 0.01");
  EXPECT_EQ(job.engine, "native");
  std::ofstream(bad) << "name = \"e\"\nengine = \"liggghts\"\n";
  EXPECT_EQ(load_micromacro_job(bad).engine, "liggghts");
  std::ofstream(bad) << "name = \"e\"\nengine = \"lammps\"\n";
  expect_config_error([&] { load_micromacro_job(bad); }, bad.string() + ":2: field 'engine': 'lammps' is not 'native' or 'liggghts'");
  fs::remove(bad);
}

}  // namespace
