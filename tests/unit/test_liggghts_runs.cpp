// Real LIGGGHTS at CI scale (a few seconds), and fake executables for failure classes.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/text_file.hpp"
#include "evaluate/checks.hpp"
#include "liggghts/deck_writer.hpp"
#include "analysis/objective.hpp"
#include "io/config.hpp"
#include "liggghts/engine.hpp"

using namespace graincal;
namespace fs = std::filesystem;

namespace {
const std::string kData = GRAINCAL_TEST_DATA;

Scenario ci_scenario() { return load_scenario_file(kData + "/ci_scale/scenario.toml"); }

Expected<SimulationResult> run_with(const std::string& executable, const Scenario& s, const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  liggghts::LiggghtsEngine engine({executable, 1, dir / "packings", {}, nullptr});
  return engine.run(s, dir / "run", {});
}
}  // namespace

TEST(LiggghtsOedometer, ReachesTargetAndClosesTheForceBalance) {
  const Scenario s = ci_scenario();
  const auto r = run_with("liggghts", s, fs::temp_directory_path() / "graincal-test-oedometer");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_GT(r->particle_count, 60u);
  double peak = 0;
  for (double f : r->series.piston_force_n) peak = std::max(peak, f);
  EXPECT_GE(peak, s.protocol.target_force_n);
  EXPECT_LT(r->series.piston_force_n.back(), s.protocol.end_force_n + 1e-9);
  const RunChecks c = check_run(s, *r);
  // Static equilibrium of the bed: piston + weight = base + wall friction. Averaged over
  // 25-row windows (contact rattling is dynamics, not imbalance); 2 % is the bound.
  EXPECT_LT(c.max_force_balance_error, 0.02);
  EXPECT_GT(c.max_force_balance_error, 0.0);  // computed from real forces, not skipped
  EXPECT_NEAR(c.timestep_rayleigh_fraction, 0.25, 1e-12);
  EXPECT_GT(c.fill_porosity, 0.35);
  EXPECT_LT(c.fill_porosity, 0.6);
  EXPECT_LT(c.inertial_number, 1e-3);
  EXPECT_GT(r->max_overlap_ratio, r->mean_overlap_ratio);
  // The curve the objective sees starts at the preload stage and spans the protocol.
  const Branches b = split_branches(simulated_curve(*r), s.protocol.preload_force_n);
  EXPECT_GT(b.peak_displacement_m, 0.0);
  EXPECT_GT(b.loading.size(), 50u);
}

TEST(LiggghtsFailures, LostAtomsAreClassifiedFromTheLog) {
  const fs::path dir = fs::temp_directory_path() / "graincal-test-lost";
  const auto r = run_with(kData + "/fake_liggghts/lost_atoms.sh", ci_scenario(), dir);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Failure::Kind::lost_atoms);
  EXPECT_EQ(r.error().message.substr(0, 63), "ERROR: Lost atoms: original 98 current 97 (../thermo.cpp:398) (");
}

TEST(LiggghtsFailures, NaNIsClassified) {
  const auto r = run_with(kData + "/fake_liggghts/nan.sh", ci_scenario(), fs::temp_directory_path() / "graincal-test-nan");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Failure::Kind::nan);
}

TEST(LiggghtsFailures, AHungRunIsStoppedAtItsLimitAndReported) {
  Scenario s = ci_scenario();
  s.numerics.wall_time_limit_s = 1;
  const fs::path dir = fs::temp_directory_path() / "graincal-test-hang";
  const auto r = run_with(kData + "/fake_liggghts/hang.sh", s, dir);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, Failure::Kind::timeout);
  EXPECT_EQ(r.error().message.substr(0, 34), "LIGGGHTS did not finish within 1 s");
}

// 3-sphere clumps (fix multisphere) at CI scale: filled by mass, compressed like spheres.
TEST(LiggghtsClumps, FillByMassCompressAndCloseTheForceBalance) {
  Scenario s = ci_scenario();
  s.sizes.clump_aspect_ratio = 1.6;
  s.sample_mass_kg = 0.015;  // about 75 grains of the 98-sphere CI bed's sizes
  const fs::path dir = fs::temp_directory_path() / "graincal-test-clumps";
  const auto r = run_with("liggghts", s, dir);
  ASSERT_TRUE(r) << r.error().message;
  // insert/pack adds whole bodies up to the mass: within one grain (at most 2.9e-4 kg).
  EXPECT_NEAR(r->particle_mass_kg, s.sample_mass_kg, 2.9e-4);
  EXPECT_GT(r->particle_count, 50u);
  EXPECT_LT(r->particle_count, 100u);
  // LIGGGHTS measures each template's volume by Monte Carlo (ntry 1e5: ~0.3 % in volume,
  // 0.1 % in radius) and logs the equivalent-sphere radius; the member radius from the
  // analytic clump volume must reproduce the class radius within 0.5 %.
  const std::string log = read_text_file(dir / "run" / liggghts::kLogFile);
  std::size_t pos = 0, found = 0;
  const std::string key = "radius of equivalent sphere = ";
  while ((pos = log.find(key, pos)) != std::string::npos) {
    const double r_eq = std::stod(log.substr(pos + key.size()));
    EXPECT_NEAR(r_eq / s.sizes.radius_m[found], 1.0, 5e-3) << "class " << found;
    ++found;
    pos += key.size();
  }
  EXPECT_EQ(found, s.sizes.radius_m.size());
  // The contacts see the member spheres, up to three of one body at once: the time step is
  // 0.25 / sqrt(3) of their Rayleigh time.
  EXPECT_NEAR(r->timestep_s, 0.25 / std::sqrt(3.0) * rayleigh_time_s(s.material.particle, s.sizes.min_contact_radius_m()),
              1e-15);
  EXPECT_LT(s.sizes.min_contact_radius_m(), 0.85 * s.sizes.min_radius_m());
  double peak = 0;
  for (double f : r->series.piston_force_n) peak = std::max(peak, f);
  // The deck stops loading once the force reaches the target (else it reports an error);
  // the series samples every 2.5e-4 s, ~5 um of piston travel, about 0.5 N here.
  EXPECT_GE(peak, 0.99 * s.protocol.target_force_n);
  const RunChecks c = check_run(s, *r);
  EXPECT_LT(c.max_force_balance_error, 0.02);  // the bound, as for spheres
  EXPECT_GT(c.max_force_balance_error, 0.0);
  // Members of one body overlap by design ((2 - (alpha - 1)) r = 1.4 r): they are not
  // contacts. Counted, the maximum overlap would be 1.4 radii.
  EXPECT_LT(r->max_overlap_ratio, 0.5);
  EXPECT_GT(r->max_overlap_ratio, 0.0);
}

TEST(LiggghtsClumps, ALevelledClumpBedIsRefused) {
  Scenario s = ci_scenario();
  s.sizes.clump_aspect_ratio = 1.6;
  try {
    liggghts::write_clump_deck(s);
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(),
                 "clumps (particles.clump_aspect_ratio > 1) need the fill mass (sample_mass_kg): levelling the bed "
                 "would cut clumps apart");
  }
}
