// The cuboid chamber of the pea REV study (native/chamber.hpp, analysis/chamber_observables.hpp,
// analysis/rev_decision.hpp, study/rev_study.hpp) against hand calculations and physics: a
// sphere's impact on a vertical wall against Hertz's, an impact on a wall's bottom edge against
// the geometry of first contact, a CI-scale chamber test against its own force balance, the
// observables of a linear elastic bed against their closed forms, Welch's test against a
// hand-integrated Student t tail, and a study that resumes without rerunning its runs.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <fmt/format.h>

#include "analysis/chamber_observables.hpp"
#include "analysis/rev_decision.hpp"
#include "core/error.hpp"
#include "core/pair_coefficients.hpp"
#include "core/result.hpp"
#include "io/config.hpp"
#include "io/rev_job.hpp"
#include "native/chamber.hpp"
#include "native/simulation.hpp"
#include "numerics/statistics.hpp"
#include "study/rev_study.hpp"
#include "../common/expect_config_error.hpp"

using namespace graincal;
using namespace graincal::native;
using graincal::test_support::expect_config_error;

namespace {

namespace fs = std::filesystem;
const fs::path kSource = GRAINCAL_SOURCE_DIR;
const fs::path kPea = kSource / "data" / "materials" / "pea.toml";
constexpr double pi = std::numbers::pi;

// CI scale: the brief's peas (7.3 mm) in a box 44 mm wide and high, 18 mm thick: about 80 grains.
ChamberTest ci_chamber(std::uint32_t seed) {
  ChamberTest t;
  t.material = load_material_file(kPea);
  t.sizes.radius_m = {3.65e-3};
  t.sizes.mass_fraction = {1};
  t.chamber.width_m = 0.044;
  t.chamber.thickness_m = 0.018;
  t.chamber.height_m = 0.044;
  t.chamber.fill_height_m = 0.044;
  t.packing_seed = seed;
  return t;
}

// One pea flying at `speed` in -y at a wall of normal +y at y = 0, without gravity or
// friction and with restitution 1; the wall's bottom edge at bottom_z_m, the pea's centre at z = 0.
struct Impact {
  double radius_m = 3.65e-3, speed_m_s = 0.5;
  Simulation sim;
  PairCoefficients coefficients;
  explicit Impact(double bottom_z_m) : sim(1e-7, 1e-3) {
    const MaterialSet pea = load_material_file(kPea);
    coefficients = mix_pair(pea.particle, pea.wall, PairProperties{1.0, 0.0, 0.0});
    sim.gravity_z_m_s2 = 0;
    sim.vertical_walls = {VerticalWall{0, 1, 0, bottom_z_m, coefficients, 0}};
    sim.particles.add({0, radius_m + 1e-5, 0}, radius_m, pea.particle.density_kg_m3);
    sim.particles.vy[0] = -speed_m_s;
    sim.compute_forces();
  }
  double mass_kg() const { return sim.particles.mass[0]; }
};


}  // namespace

TEST(NativeChamber, ImpactOnAVerticalWallIsHertzian) {
  Impact impact(-1.0);  // the wall reaches far below the pea: the plane
  Simulation& sim = impact.sim;
  double max_overlap = 0, impulse_y = 0;
  while (sim.particles.vy[0] < 0 || sim.loads().vertical_n[0].y > 0) {
    sim.step();
    max_overlap = std::max(max_overlap, sim.step_max_overlap_ratio() * impact.radius_m);
    impulse_y += sim.loads().vertical_n[0].y * sim.dt_s;
  }
  // Hertz: the kinetic energy 1/2 m v^2 stored as 8/15 E* sqrt(R) delta^(5/2), R = r, m* = m.
  const double expected = std::pow(15 * impact.mass_kg() * impact.speed_m_s * impact.speed_m_s /
                                       (16 * impact.coefficients.youngs_eff_pa * std::sqrt(impact.radius_m)),
                                   0.4);
  // The peak lies between two steps: at dt = 1e-7 s the overlap moves 5e-8 m per step near the
  // peak at most, under 0.1 % of it (about 5e-5 m).
  EXPECT_NEAR(max_overlap / expected, 1.0, 1e-3);
  // Elastic and frictionless: it leaves at the speed it came with, along +y only, and the
  // wall's impulse is the momentum change 2 m v (velocity Verlet conserves energy to O(dt^2)).
  EXPECT_NEAR(sim.particles.vy[0] / impact.speed_m_s, 1.0, 1e-6);
  EXPECT_EQ(sim.particles.vz[0], 0.0);
  EXPECT_NEAR(impulse_y / (2 * impact.mass_kg() * impact.speed_m_s), 1.0, 1e-3);
}

TEST(NativeChamber, AGrainBelowAWallTouchesItsBottomEdge) {
  // The edge half a radius above the centre: contact starts where the edge line is one radius
  // from the centre, at y = sqrt(r^2 - (r/2)^2), and pushes the grain down and back.
  Impact impact(0.5 * 3.65e-3);
  Simulation& sim = impact.sim;
  double first_contact_y = -1;
  while (sim.particles.vy[0] < 0 || sim.loads().vertical_n[0].y > 0) {
    const double y_before = sim.particles.y[0];
    sim.step();
    if (first_contact_y < 0 && sim.loads().vertical_n[0].y > 0) first_contact_y = y_before;
  }
  const double r = impact.radius_m;
  // Within one step's travel (v dt = 5e-8 m).
  EXPECT_NEAR(first_contact_y, std::sqrt(r * r - 0.25 * r * r), 1e-7);
  const double speed = std::hypot(sim.particles.vy[0], sim.particles.vz[0]);
  EXPECT_NEAR(speed / impact.speed_m_s, 1.0, 1e-6);  // elastic, frictionless
  EXPECT_GT(sim.particles.vy[0], 0);
  EXPECT_LT(sim.particles.vz[0], -0.1 * impact.speed_m_s);  // deflected away from the edge
}

TEST(NativeChamber, CiScaleTestBalancesItsForces) {
  const ChamberTest t = ci_chamber(3);
  const ChamberResult r = run_chamber(t, {});
  const ChamberObservables o = observe_chamber(r, t.chamber);
  // Porosity of the levelled bed by hand: N equal spheres in the box to the fill height.
  const double solid = static_cast<double>(r.particle_count) * 4.0 / 3.0 * pi * std::pow(3.65e-3, 3);
  EXPECT_NEAR(o.porosity, 1 - solid / (0.044 * 0.018 * 0.044), 1e-12);
  EXPECT_NEAR(r.particle_mass_kg, solid * t.material.particle.density_kg_m3, 1e-12);
  EXPECT_GT(r.particle_count, 50u);
  // Settled before the lid: base and wall friction carry the weight. The fill settles to a
  // kinetic energy of 1e-9 J per grain; the residual motion is far below 1 % of the weight.
  const ChamberSeries& s = r.series;
  std::size_t first_approach = 0;
  while (s.stage[first_approach] != static_cast<int>(Stage::approach)) ++first_approach;
  const double weight = r.particle_mass_kg * 9.81;
  EXPECT_NEAR((s.base_force_n[first_approach] + s.wall_vertical_force_n[first_approach]) / weight, 1.0, 0.01);
  // At the peak: base + wall friction = lid + weight. The lid moves (inertial number about 1e-3,
  // the brief's quasi-static loading sped up 2000 times); measured 0.3 %, 2 % leaves the
  // bed's own accelerations room.
  EXPECT_LT(o.peak_force_balance_error, 0.02);
  EXPECT_GE(o.peak_sigma_z_pa, t.protocol.target_pressure_pa);
  EXPECT_LT(o.peak_sigma_z_pa, 1.05 * t.protocol.target_pressure_pa);  // one output row of overshoot
  // The walls press on the bed; in a box 2.5 grains thick both ratios lie between 0 and 1.
  EXPECT_GT(o.k_x, 0.05);
  EXPECT_LT(o.k_x, 1.0);
  EXPECT_GT(o.k_y, 0.05);
  EXPECT_LT(o.k_y, 1.0);
  EXPECT_GT(o.effective_modulus_pa, 1e6);  // the unloading is resolved and stiff
  EXPECT_FALSE(o.step_moduli.empty());
}

TEST(ChamberObservables, ALinearElasticBedGivesItsModulusAndRatios) {
  // A synthetic series: loading sigma = M_l eps, lateral = K_l sigma + 2 kPa (x) and
  // K_l sigma (y); unloading sigma = M_u (eps - eps_p), lateral changing by K_u per sigma.
  const CuboidChamber c{0.12, 0.12, 0.03, 0.001, 0.12, 0.5};
  const double h0 = 0.1, m_load = 20e6, m_unload = 80e6, k_load = 0.4, k_unload = 0.2, peak = 100e3;
  ChamberResult r;
  r.fill_porosity = 0.4;
  ChamberSeries& s = r.series;
  const double area = c.width_m * c.thickness_m;
  auto row = [&](Stage stage, double eps, double sigma, double lateral_x, double lateral_y) {
    const double z = h0 * (1 - eps);
    s.time_s.push_back(static_cast<double>(s.size()));
    s.stage.push_back(static_cast<int>(stage));
    s.lid_z_m.push_back(z);
    s.lid_force_n.push_back(sigma * area);
    s.base_force_n.push_back(sigma * area);
    s.wall_normal_force_n[0].push_back(lateral_x * c.thickness_m * z);
    s.wall_normal_force_n[1].push_back(lateral_x * c.thickness_m * z);
    s.wall_normal_force_n[2].push_back(lateral_y * c.width_m * (z - c.wall_floor_gap_m));
    s.wall_normal_force_n[3].push_back(lateral_y * c.width_m * (z - c.wall_floor_gap_m));
    s.wall_vertical_force_n.push_back(0);
    s.kinetic_energy_j.push_back(0);
  };
  row(Stage::approach, 0, 0, 0, 0);
  const double eps_peak = peak / m_load;
  for (int i = 1; i <= 200; ++i) {
    const double sigma = peak * i / 200.0;
    row(Stage::loading, (sigma - 1e3) / m_load, sigma, k_load * sigma + 2e3, k_load * sigma);
  }
  const double eps_at_peak = (peak - 1e3) / m_load;
  for (int i = 1; i <= 100; ++i) {
    const double sigma = peak * (1 - 0.99 * i / 100.0);
    const double drop = peak - sigma;
    row(Stage::unloading, eps_at_peak - drop / m_unload, sigma, k_load * peak + 2e3 - k_unload * drop, k_load * peak - k_unload * drop);
  }
  (void)eps_peak;
  const ChamberObservables o = observe_chamber(r, c);
  // The seating row (1 kPa) is the strain origin: the loading line passes through it exactly.
  EXPECT_NEAR(o.seated_height_m, h0, 1e-15);
  EXPECT_NEAR(o.unloading_constrained_modulus_pa / m_unload, 1.0, 1e-9);
  EXPECT_NEAR(o.unloading_lateral_ratio, k_unload, 1e-9);
  // E = M (1 - 2 k^2 / (1 + k)), the isotropic elastic identity with nu = k / (1 + k).
  const double nu = k_unload / (1 + k_unload);
  EXPECT_NEAR(o.effective_modulus_pa / (m_unload * (1 + nu) * (1 - 2 * nu) / (1 - nu)), 1.0, 1e-9);
  EXPECT_NEAR(o.k_x, k_load + 2e3 / 50e3, 1e-9);  // at 50 kPa
  EXPECT_NEAR(o.k_y, k_load, 1e-9);
  ASSERT_FALSE(o.step_moduli.empty());
  const double nu_load = k_load / (1 + k_load);
  for (const StepModulus& m : o.step_moduli)
    EXPECT_NEAR(m.modulus_pa / (m_load * (1 + nu_load) * (1 - 2 * nu_load) / (1 - nu_load)), 1.0, 1e-9) << m.sigma_z_pa;
  EXPECT_NEAR(o.peak_sigma_z_pa, peak, 1e-6);
  EXPECT_NEAR(o.peak_force_balance_error, 0, 1e-12);  // no weight, no friction: base = lid
}

TEST(RevDecision, WelchTestAgainstAHandIntegratedTail) {
  // {1,2,3} against {4,5,6}: t = 3 / sqrt(2/3) = 3.674, 4 degrees of freedom; the two-sided tail
  // integrated by Simpson's rule (1e5 panels, python): 0.0213116.
  EXPECT_NEAR(welch_t_test_p_value({1, 2, 3}, {4, 5, 6}), 0.0213116, 1e-6);
  EXPECT_EQ(welch_t_test_p_value({2, 2}, {2, 2}), 1.0);
  EXPECT_TRUE(std::isnan(welch_t_test_p_value({1}, {2, 3})));
}

TEST(RevDecision, TheThinnestThicknessFromWhichEveryQuantityAgrees) {
  const auto quantity = [](std::vector<std::vector<double>> values) {
    return rev_quantity("q", "q", "", 1, std::move(values));
  };
  const RevQuantity porosity = quantity({{0.50, 0.51, 0.52}, {0.45, 0.46, 0.44}, {0.44, 0.45, 0.46}, {0.45, 0.44, 0.46}});
  const RevQuantity k = quantity({{0.6, 0.62, 0.61}, {0.50, 0.51, 0.49}, {0.40, 0.41, 0.39}, {0.40, 0.42, 0.41}});
  const RevDecision d = decide_rev({0.008, 0.021, 0.033, 0.044}, {porosity, k}, 0.05, 0.1);
  EXPECT_EQ(d.quantities[0].first_representative, 1u);  // porosity from 21 mm
  EXPECT_EQ(d.quantities[1].first_representative, 2u);  // k_x from 33 mm
  EXPECT_EQ(d.first_representative, 2u);
  EXPECT_DOUBLE_EQ(d.rev_thickness_m(), 0.033);
  EXPECT_FALSE(d.open_ended());
  // A thin specimen that happens to match does not count while a thicker one differs.
  const RevDecision g = decide_rev(
      {1, 2, 3, 4}, {quantity({{1.9, 2, 2.1}, {7.9, 8, 8.1}, {1.9, 2, 2.1}, {1.9, 2, 2.1}})}, 0.05, 0.1);
  EXPECT_EQ(g.first_representative, 2u);
  // Nor does one whose scatter hides any difference: Welch finds none (p = 0.9), but the means
  // are not shown to agree within 10 %: the REV stays at the thickest. With standard deviations
  // 50 and 2 and the margin 10, (1.645 + 0.842)^2 (50^2 + 2^2) / 10^2 = 154.8 seeds would.
  const RevDecision wide = decide_rev({1, 2}, {quantity({{50, 100, 150}, {98, 100, 102}})}, 0.05, 0.1);
  EXPECT_GT(wide.quantities[0].p_value[0], 0.5);
  EXPECT_GT(wide.quantities[0].equivalence_p_value[0], 0.05);
  EXPECT_TRUE(wide.open_ended());
  EXPECT_EQ(wide.quantities[0].seeds_to_decide, 155);
  // A difference found but within the margin does not disqualify: porosity 1 % apart on a
  // tight scatter (Welch p = 0.004) agrees within 10 %.
  const RevDecision tight = decide_rev({1, 2}, {quantity({{0.454, 0.455, 0.453}, {0.449, 0.450, 0.448}})}, 0.05, 0.1);
  EXPECT_LT(tight.quantities[0].p_value[0], 0.01);
  EXPECT_EQ(tight.first_representative, 0u);
}

TEST(RevDecision, EquivalenceTestAgainstAHandIntegratedTail) {
  // {1,2,3} against {1.1,2.1,3.1} within +-2: the nearer bound gives t = 1.9 / sqrt(2/3) =
  // 2.327 on 4 degrees of freedom; its one-sided tail by Simpson's rule (python): 0.0402575.
  EXPECT_NEAR(welch_equivalence_p_value({1, 2, 3}, {1.1, 2.1, 3.1}, 2.0), 0.0402575, 1e-6);
  EXPECT_EQ(welch_equivalence_p_value({2, 2}, {2.5, 2.5}, 1.0), 0.0);
  EXPECT_EQ(welch_equivalence_p_value({2, 2}, {3.5, 3.5}, 1.0), 1.0);
}

TEST(RevStudy, ResumesWithoutRerunningFinishedRuns) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("graincal_rev_resume_{}", ::getpid());
  fs::remove_all(dir);
  RevJob job;
  job.name = "resume";
  job.run_dir = dir;
  job.base = ci_chamber(1);
  job.thicknesses_m = {0.012, 0.018};
  job.packing_seeds = {1, 2};
  const ChamberRunner native = make_chamber_runner("native");
  const RevStudy first = run_rev_study(job, native);
  EXPECT_EQ(first.simulated, 4u);
  EXPECT_EQ(first.failed, 0u);
  const RevStudy again = run_rev_study(job, native);
  EXPECT_EQ(again.simulated, 0u);
  EXPECT_EQ(again.reused, 4u);
  for (std::size_t q = 0; q < first.decision.quantities.size(); ++q)
    EXPECT_EQ(first.decision.quantities[q].values, again.decision.quantities[q].values);
  // A run killed before it wrote its result is run again, and only it.
  fs::remove(first.runs[1].folder / "result.json");
  const RevStudy resumed = run_rev_study(job, native);
  EXPECT_EQ(resumed.simulated, 1u);
  EXPECT_EQ(resumed.reused, 3u);
  EXPECT_EQ(resumed.decision.quantities[0].values, first.decision.quantities[0].values);  // the same bits
  fs::remove_all(dir);
}

TEST(RevJob, TheBundledJobReadsAndBadFieldsAreNamed) {
  const RevJob job = load_rev_job(kSource / "data" / "examples" / "pea_rev" / "job.toml");
  EXPECT_EQ(job.thicknesses_m, (std::vector<double>{0.008, 0.021, 0.033, 0.044}));
  EXPECT_DOUBLE_EQ(job.base.material.particle.shear_modulus_pa, 560e6);  // pea.toml unchanged
  EXPECT_DOUBLE_EQ(job.base.protocol.lid_speed_m_s, 0.35e-3 / 60);
  EXPECT_DOUBLE_EQ(job.base.chamber.wall_floor_gap_m, 1e-3);
  const fs::path bad = fs::temp_directory_path() / fmt::format("graincal_rev_bad_{}.toml", ::getpid());
  const auto write = [&](const std::string& chamber, const std::string& numerics) {
    std::ofstream(bad) << fmt::format(
        "name = \"bad\"\nmaterial = \"{}\"\n[particles]\ndistribution = \"discrete\"\nradius_m = [\"3.65 mm\"]\n"
        "mass_fraction = [1.0]\n[chamber]\n{}\n[numerics]\n{}\n",
        kPea.string(), chamber, numerics);
  };
  write("thicknesses_m = [\"7 mm\", \"21 mm\"]", "packing_seeds = [1, 2]");
  expect_config_error([&] { load_rev_job(bad); },
                      bad.string() + ":8: field 'chamber.thicknesses_m': 7 mm does not take a grain of 7.3 mm");
  write("wall_floor_gap_m = \"4 mm\"", "packing_seeds = [1, 2]");
  expect_config_error([&] { load_rev_job(bad); }, bad.string() +
                                                       ":8: field 'chamber.wall_floor_gap_m': must be in [0, 3.65 mm) "
                                                       "(below the smallest grain's radius, or grains pass under the wall)");
  write("", "packing_seeds = [1]");
  expect_config_error([&] { load_rev_job(bad); },
                      bad.string() + ":10: field 'numerics.packing_seeds': the REV test compares seed scatter: it needs at "
                                     "least two seeds");
  fs::remove(bad);
}
