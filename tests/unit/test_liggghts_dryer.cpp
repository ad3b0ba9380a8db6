// The dryer channel on LIGGGHTS (liggghts/dryer_deck.hpp, liggghts/dryer_output.hpp): the
// grain's volume against the native kernel's quadrature, the deck's geometry and numbers, the
// dump reader, the outputs of grains on known paths against hand calculations (and the errors
// of outputs that do not fit), and a CI-scale channel run on LIGGGHTS whose momentum balance
// closes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <regex>

#include <fmt/format.h>

#include "liggghts/dryer_deck.hpp"
#include "liggghts/dryer_output.hpp"
#include "liggghts/output_parser.hpp"
#include "native/rigid_bodies.hpp"
#include "study/dryer_sweep.hpp"
#include "../common/ci_dryer.hpp"

using namespace graincal;
using namespace graincal::liggghts;

namespace {

namespace fs = std::filesystem;

// The native CI channel (tests/common/ci_dryer.hpp) with the full-size slab of 15 mm:
// LIGGGHTS inserts a grain only where its bounding sphere (a grain length across) fits.
DryerTest ci_dryer(double grain_wall_friction, double particle_friction) {
  DryerTest t = test_scenarios::ci_dryer(grain_wall_friction, particle_friction);
  t.channel.depth_m = 0.015;
  t.flow.settle_s = 0.3;
  t.flow.measure_s = 0.2;
  return t;
}

TEST(DryerGrain, TheUnionVolumeIsTheNativeQuadratures) {
  // The quadrature is exact for the disc areas (quadratic in the axis), so both agree to rounding.
  for (double aspect : {1.0, 1.5, 2.0, 2.9}) {
    DryerGrain g;
    g.member_radius_m = 1.6e-3;
    g.clump_aspect_ratio = aspect;
    const double native = native::three_sphere_row_properties(g.member_radius_m, aspect, 1000).mass_kg / 1000;
    EXPECT_NEAR(g.volume_m3(), native, 1e-12 * native) << aspect;
  }
}

TEST(DryerDeck, TheChannelCaseAndStepsAreTheTests) {
  DryerTest t = ci_dryer(0.7, 0.2);
  const DeckFiles deck = write_dryer_deck(t);
  const std::string& text = deck.at(kDeckName);
  // Only numbers and LIGGGHTS words: the material's names and source stay out.
  EXPECT_EQ(text.find("wheat"), std::string::npos);
  // Types 1 grain, 2 steel (wall, baffles, floor), 3 frictionless: the case's frictions.
  EXPECT_NE(text.find("coefficientFriction peratomtypepair 3 0.20000000000000001 0.69999999999999996 0 "
                      "0.69999999999999996 0.69999999999999996 0 0 0 0\n"),
            std::string::npos);
  EXPECT_NE(text.find("coefficientRollingFriction peratomtypepair 3 0.01 0.01 0 0.01 0.01 0 0 0 0\n"), std::string::npos);
  EXPECT_NE(text.find("fix steel all wall/gran model hertz tangential history rolling_friction cdt primitive type 2 xplane 0.0"),
            std::string::npos);
  EXPECT_NE(text.find("primitive type 3 xplane 0.029999999999999999 store_force yes"), std::string::npos);
  EXPECT_NE(text.find("boundary f f p\n"), std::string::npos);
  // The period is the box's height; the pour's region stops two radii below its top.
  const double height = t.channel.height_m();
  EXPECT_NE(text.find(fmt::format(" 0.0 {:.17g} units box\ncreate_box", height)), std::string::npos);
  EXPECT_NE(text.find(fmt::format("region whole block 0.0 0.029999999999999999 0.0 0.014999999999999999 0.0 {:.17g} units box",
                                  height - 2 * t.grain.member_radius_m)),
            std::string::npos);
  // The grains the pour aims at: the fill fraction of the period over a grain's volume.
  const long target = std::lround(0.58 * 0.03 * 0.015 * height / t.grain.volume_m3());
  EXPECT_NE(text.find(fmt::format("particles_in_region {}\n", target)), std::string::npos);
  // The floor goes before the warm-up; the window starts on a sample.
  EXPECT_LT(text.find("unfix floor"), text.find("write_dump"));
  const DryerDeckSteps s = dryer_deck_steps(t);
  EXPECT_EQ((s.pour + s.warm_up) % s.sample_every, 0);
  EXPECT_NEAR(static_cast<double>(s.sample_every) * dryer_timestep_s(t), t.flow.sample_interval_s, dryer_timestep_s(t));
  EXPECT_NE(text.find(fmt::format("run {}\nprint \"GRAINCAL_DRYER_DONE\"", s.sample_every * (s.samples + 1))),
            std::string::npos);
  // The baffle: two facets from its root on the steel wall to its tip, across the slab.
  const std::string& stl = deck.at(kDryerBafflesMesh);
  const std::regex vertex(R"(vertex (\S+) (\S+) (\S+))");
  std::size_t vertices = 0;
  for (auto it = std::sregex_iterator(stl.begin(), stl.end(), vertex); it != std::sregex_iterator(); ++it, ++vertices) {
    const double x = std::stod((*it)[1]), y = std::stod((*it)[2]), z = std::stod((*it)[3]);
    EXPECT_TRUE(y == 0 || y == t.channel.depth_m) << y;
    if (x == 0) EXPECT_DOUBLE_EQ(z, t.channel.baffle_root_z_m(0));
    else {
      EXPECT_DOUBLE_EQ(x, t.channel.baffle_tip_x_m());
      EXPECT_DOUBLE_EQ(z, t.channel.baffle_tip_z_m(0));
    }
  }
  EXPECT_EQ(vertices, 6u);
}

TEST(DryerDeck, AnImpossibleChannelIsRefusedWithItsField) {
  DryerTest t = ci_dryer(0.3, 0.3);
  t.flow.dead_speed_fraction = 1.5;
  try {
    write_dryer_deck(t);
    ADD_FAILURE() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "dryer channel: [flow] dead_speed_fraction: must be in (0, 1)");
  }
}

TEST(DumpFrames, EveryFrameAndItsErrors) {
  const std::string frame = "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS ff ff pp\n0 1\n0 1\n0 1\n"
                            "ITEM: ATOMS id mol x z\n1 1 0.5 {}\n2 1 0.25 0.125\n";
  const std::string text = fmt::format(fmt::runtime(frame), 10, 0.75) + fmt::format(fmt::runtime(frame), 20, 0.5);
  const auto frames = parse_dump_frames(text, "f.dump", {"z", "id"});
  ASSERT_TRUE(frames) << frames.error().message;
  ASSERT_EQ(frames->size(), 2u);
  EXPECT_EQ((*frames)[1].step, 20);
  EXPECT_EQ((*frames)[1].atoms, 2u);
  EXPECT_EQ((*frames)[1].values, (std::vector<double>{0.5, 1, 0.125, 2}));
  EXPECT_EQ(parse_dump_frames(text, "f.dump", {"vz"}).error().message, "f.dump:9: the dump has no column 'vz'");
  EXPECT_EQ(parse_dump_frames(text.substr(0, text.size() - 15), "f.dump", {"z"}).error().message,
            "f.dump:22: the frame of step 20 ends after 1 of 2 atoms");
  EXPECT_EQ(parse_dump_frames(fmt::format(fmt::runtime(frame), 10, "nan"), "f.dump", {"z"}).error().message,
            "f.dump:10: 'nan' is not a finite number");
  EXPECT_EQ(parse_dump_frames(text + fmt::format(fmt::runtime(frame), 20, 0.5), "f.dump", {"z"}).error().message,
            "f.dump:24: the time steps do not increase");
}

// Three grains sampled every 10 ms for 0.4 s after the run's first sample: grain 1 falls at
// 0.5 m/s from z = 0.1 m through the period's bottom (at 0.2 s), grain 2 rests at mid-height,
// grain 3 rests upright across the period's boundary (its members at z = -1.1, 0.5 and 2.1
// mm, the lowest written at its image 118.9 mm); the walls carry the weight, the baffles all
// but 0.1 N.
struct KnownPaths {
  DryerTest test = ci_dryer(0.3, 0.3);
  DryerOutputs outputs;
  double mass_kg = 5.8e-5, period_m = 0, dt = 0;
  long every = 0;
  KnownPaths() {
    test.channel.width_m = 0.05;
    test.channel.baffle_count = 2;
    test.channel.baffle_spacing_m = 0.06;
    period_m = test.channel.height_m();
    dt = dryer_timestep_s(test);
    every = std::lround(0.01 / dt);
    const double r = test.grain.member_radius_m;
    const auto wrap = [&](double z) { return z - period_m * std::floor(z / period_m); };
    outputs.members.step = 1000 * every;
    outputs.members.atoms = 9;
    outputs.members.values = {1, 1, 0.020 - r, 0.007, 0.1, 2, 1, 0.020, 0.007, 0.1, 3, 1, 0.020 + r, 0.007, 0.1,
                              4, 2, 0.030 - r, 0.007, 0.05, 5, 2, 0.030, 0.007, 0.05, 6, 2, 0.030 + r, 0.007, 0.05,
                              7, 3, 0.040, 0.007, wrap(0.0005 - r), 8, 3, 0.040, 0.007, 0.0005, 9, 3, 0.040, 0.007, 0.0005 + r};
    for (long k = 0; k <= 41; ++k) {
      const double t = 0.01 * static_cast<double>(k - 1);  // the window's time: 0 at its first sample
      DumpFrame f;
      f.step = (1000 + k) * every;
      f.atoms = 3;
      f.values = {2, 1, 0.020, 0.007, wrap(0.1 - 0.5 * t), 0, 0, -0.5, mass_kg, 5, 2, 0.030, 0.007, 0.05, 0, 0, 0, mass_kg,
                  8, 3, 0.040, 0.007, 0.0005, 0, 0, 0, mass_kg};
      outputs.flow.push_back(f);
      if (k > 0) outputs.forces.push_back({static_cast<double>(f.step), 0.1, 0, 3 * mass_kg * 9.81 - 0.1});
      outputs.overlaps.push_back({static_cast<double>(f.step), (k == 0 ? 0.3 : k == 7 ? 0.2 : 0.1) * r});
    }
    outputs.members_name = "m.dump";
    outputs.flow_name = "f.dump";
    outputs.forces_name = "forces.txt";
  }
};

TEST(DryerOutputs, GrainsOnKnownPathsGiveTheHandCalculatedObservables) {
  const KnownPaths k;
  const auto result = dryer_result_from_outputs(k.test, k.outputs);
  ASSERT_TRUE(result) << result.error().message;
  const DryerResult& r = *result;
  EXPECT_EQ(r.grain_count, 3u);
  EXPECT_DOUBLE_EQ(r.window_s, 40 * static_cast<double>(k.every) * k.dt);
  // Momentum: (1/H) m v through any cross-section, one grain moving.
  EXPECT_NEAR(r.mass_flow_kg_s, k.mass_kg * 0.5 / k.period_m, 1e-12);
  // One crossing of the period's bottom in the window; grain 3 sits across the boundary and
  // crosses nothing (its centre is its middle member, not the one written at the top).
  EXPECT_NEAR(r.mass_flow_counted_kg_s, k.mass_kg / r.window_s, 1e-12);
  EXPECT_DOUBLE_EQ(r.dead_zone_fraction, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(r.weight_n, 3 * k.mass_kg * 9.81);
  EXPECT_DOUBLE_EQ(r.steel_wall_force_z_n, 0.1);
  EXPECT_NEAR(r.baffle_force_z_n, r.weight_n - 0.1, 1e-15);
  EXPECT_EQ(r.momentum_change_z_kg_m_s, 0);
  // The largest overlap of the window (the run's first sample is not the window's).
  EXPECT_DOUBLE_EQ(r.max_overlap_ratio, 0.2);
}

TEST(DryerOutputs, OutputsThatDoNotFitAreRefusedWithTheirFileAndStep) {
  const long step = [] { return KnownPaths().outputs.flow[3].step; }();
  {
    KnownPaths k;
    k.outputs.flow[3].values[18] = 7;  // grain 3 by an end member
    EXPECT_EQ(dryer_result_from_outputs(k.test, k.outputs).error().message,
              fmt::format("f.dump: step {}: grain 3 is sampled by atom 7, not by its centre member 8", step));
  }
  {
    KnownPaths k;
    k.outputs.flow[3].values[4] += 0.06;  // grain 1 jumps 55 mm in 10 ms
    EXPECT_EQ(dryer_result_from_outputs(k.test, k.outputs).error().message,
              fmt::format("f.dump: step {}: grain 1 moved 0.055 m along the period between two samples, too far to tell "
                          "its image: shorten [flow] sample_interval_s",
                          step));
  }
  {
    KnownPaths k;
    k.outputs.flow[3].values[2] = -0.002;
    EXPECT_EQ(dryer_result_from_outputs(k.test, k.outputs).error().message,
              fmt::format("f.dump: step {}: grain 1 left the channel (x -0.002, y 0.007 m)", step));
  }
  {
    KnownPaths k;
    k.outputs.forces.pop_back();
    EXPECT_EQ(dryer_result_from_outputs(k.test, k.outputs).error().message,
              fmt::format("forces.txt: 39 rows within the window's steps {} to {}, for 40 sample intervals",
                          k.outputs.flow[1].step, k.outputs.flow.back().step));
  }
  {
    KnownPaths k;
    k.outputs.members.atoms = 8;
    k.outputs.members.values.resize(40);
    EXPECT_EQ(dryer_result_from_outputs(k.test, k.outputs).error().message, "m.dump: grain 3 has 2 members, not 3");
  }
  {
    KnownPaths k;
    k.outputs.members.values[8] += 0.2 * k.test.grain.member_radius_m;  // grain 1 bent: its centre member moved in y
    EXPECT_EQ(dryer_result_from_outputs(k.test, k.outputs).error().message,
              "m.dump: no member of grain 1 sits at its centre (nearest 0.000213 m off)");
  }
  {
    KnownPaths k;
    k.outputs.flow.resize(2);
    EXPECT_EQ(dryer_result_from_outputs(k.test, k.outputs).error().message,
              "f.dump: 2 sample(s); the window needs two after the first");
  }
}

// A CI-scale channel (about 230 grains, one baffle) on LIGGGHTS through the sweep: the
// window's momentum balance closes (walls - weight = momentum change / window: the sum over
// the steps of the per-step mean forces, whose ends differ from velocity Verlet's half kicks
// by about (F_end - F_start) dt / 2 over the window, 3e-5 of the weight, and six-digit output
// 1e-6: 1e-4 holds it; the full-size run closed to 4e-6), the frictionless walls carry
// nothing, the pour filled the period, and a second sweep reads the case back.
TEST(LiggghtsDryer, ACiScaleChannelBalancesItsMomentumAndIsKept) {
  DryerJob job;
  job.name = "ci-liggghts";
  job.engine = "liggghts";
  job.run_dir = fs::temp_directory_path() / fmt::format("graincal_liggghts_dryer_{}", ::getpid());
  fs::remove_all(job.run_dir);
  job.base = ci_dryer(0.5, 0.5);
  job.wall_frictions = {0.5};
  job.particle_frictions = {0.5};
  const DryerSweep first = run_dryer_sweep(job);
  ASSERT_EQ(first.failed, 0u) << first.cases[0].run.error;
  const DryerResult& r = first.cases[0].result;
  const double walls = r.steel_wall_force_z_n + r.baffle_force_z_n + r.smooth_wall_force_z_n;
  fmt::print("{} grains, {:.1f} g/s, walls {:.6g} N, weight {:.6g} N, dP/dt {:.3g} N, overlap {:.3f}\n", r.grain_count,
             1e3 * r.mass_flow_kg_s, walls, r.weight_n, r.momentum_change_z_kg_m_s / r.window_s, r.max_overlap_ratio);
  EXPECT_NEAR(walls - r.weight_n, r.momentum_change_z_kg_m_s / r.window_s, 1e-4 * r.weight_n);
  EXPECT_EQ(r.smooth_wall_force_z_n, 0);  // frictionless and vertical: no vertical force
  EXPECT_GT(r.baffle_force_z_n, 0);
  EXPECT_GT(r.steel_wall_force_z_n, 0);
  // A period filled at random loose packing to the pour's top holds about 0.8 of the grains
  // that 0.58 would (1042 of 1281 at full size); below 0.6 the pour left part of it empty.
  const DryerTest& t = job.base;
  const double target = 0.58 * t.channel.width_m * t.channel.depth_m * t.channel.height_m() / t.grain.volume_m3();
  EXPECT_GT(static_cast<double>(r.grain_count), 0.6 * target);
  EXPECT_LE(static_cast<double>(r.grain_count), target);
  EXPECT_GT(r.transit.passages, 0u);
  EXPECT_GT(r.max_overlap_ratio, 0);
  EXPECT_LT(r.max_overlap_ratio, 0.15);  // the step resolves the contacts (7.5 % at full size)
  const fs::path vtk = first.cases[0].run.folder / "vtk";
  for (const char* file : {"particles.pvd", "channel.vtp", "flow_field.vti"}) EXPECT_TRUE(fs::exists(vtk / file)) << file;
  const DryerSweep second = run_dryer_sweep(job);
  EXPECT_EQ(second.reused, 1u);
  EXPECT_EQ(second.cases[0].result.mass_flow_kg_s, r.mass_flow_kg_s);
  fs::remove_all(job.run_dir);
}

}  // namespace
