// The triaxial test on LIGGGHTS (liggghts/triaxial_deck.hpp, liggghts/triaxial_output.hpp):
// the deck's walls, servo gains, contact matrices, start and step counts against the test's
// numbers; the reader against hand-made rows and its errors; a simple cubic lattice's modulus
// and Poisson ratio against springs in series (the native test's hand calculation); and a
// CI-scale random specimen against the native run from the same jammed gas.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "analysis/micromacro.hpp"
#include "core/pair_coefficients.hpp"
#include "liggghts/engine.hpp"
#include "liggghts/triaxial_deck.hpp"
#include "liggghts/triaxial_output.hpp"
#include "native/triaxial.hpp"
#include "../common/expect_config_error.hpp"
#include "../common/triaxial_specimens.hpp"

using namespace graincal;

namespace {

namespace fs = std::filesystem;
constexpr double pi = std::numbers::pi;

TriaxialTest ci_test(double stiffness_ratio) { return test_support::ci_triaxial_test(stiffness_ratio); }

using test_support::lattice;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("graincal_liggghts_triaxial_{}_{}", name, ::getpid());
  fs::remove_all(dir);
  return dir;
}

// The numbers of the deck line that starts with `prefix` (its words after the prefix that
// read as numbers).
std::vector<double> numbers_after(const std::string& deck, const std::string& prefix) {
  std::istringstream lines(deck);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(prefix, 0) != 0) continue;
    std::istringstream words(line.substr(prefix.size()));
    std::vector<double> out;
    for (std::string w; words >> w;) {
      try {
        std::size_t used = 0;
        const double v = std::stod(w, &used);
        if (used == w.size()) out.push_back(v);
      } catch (const std::exception&) {
      }
    }
    return out;
  }
  ADD_FAILURE() << "no line starting with '" << prefix << "'";
  return {};
}

InitialSlopes slopes_of(const TriaxialTest& t, const TriaxialResult& r) {
  const double scale = contact_strain_scale(t);
  return initial_slopes(r.loading, t.protocol.strain_window_start * scale, t.protocol.strain_window * scale);
}

TEST(LiggghtsTriaxialDeck, WallsServoGainsContactsAndStepsAreTheTestsOwn) {
  TriaxialTest t = ci_test(0.4);
  const TriaxialPacking start = lattice(t, 3);
  const double side = start.side_m;
  const liggghts::DeckFiles files = liggghts::write_triaxial_deck(t, start);
  ASSERT_EQ(files.size(), 8u);  // in.deck, triaxial.data, six walls
  const std::string& deck = files.at("in.deck");
  // The servo law of the native run: top speed beyond the band, proportional within it
  // (kp = 1 / band); the top speed is above the loading speed here, so it is vel_max.
  const double top = servo_top_speed_m_s(t), load = loading_speed_m_s(t);
  ASSERT_GT(top, load);
  const std::vector<std::string> names = {"xlo", "xhi", "ylo", "yhi", "zlo", "zhi"};
  const double axes[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (std::size_t k = 0; k < 6; ++k) {
    const std::string prefix = "fix w" + names[k] + " all mesh/surface/stress/servo file wall_" + names[k] + ".stl type 2 com";
    const std::vector<double> v = numbers_after(deck, prefix);
    ASSERT_EQ(v.size(), 10u) << names[k];  // com (3), axis (3), vel_max, kp, ki, kd
    const int axis = static_cast<int>(k / 2);
    // The reference point is the face's centre; the axis is the inward normal.
    EXPECT_DOUBLE_EQ(v[static_cast<std::size_t>(axis)] - (axis == 2 ? 0.5 * side : 0.0), -axes[k][axis] * 0.5 * side) << names[k];
    for (int j = 0; j < 3; ++j) EXPECT_EQ(v[3 + static_cast<std::size_t>(j)], axes[k][j]) << names[k];
    EXPECT_DOUBLE_EQ(v[6], top);
    EXPECT_DOUBLE_EQ(v[7], 1 / t.numerics.servo_band);
    EXPECT_EQ(v[8], 0);
    EXPECT_EQ(v[9], 0);
    // Each wall is one facet on its face that covers the whole face.
    const std::string& stl = files.at("wall_" + names[k] + ".stl");
    std::vector<std::array<double, 3>> vertices;
    std::istringstream lines(stl);
    for (std::string line; std::getline(lines, line);) {
      std::istringstream words(line);
      std::string key;
      std::array<double, 3> c{};
      if (words >> key && key == "vertex" && words >> c[0] >> c[1] >> c[2]) vertices.push_back(c);
    }
    ASSERT_EQ(vertices.size(), 3u) << names[k];
    const double face = axis == 2 ? (axes[k][2] > 0 ? 0.0 : side) : -axes[k][axis] * 0.5 * side;
    for (const auto& c : vertices) EXPECT_NEAR(c[static_cast<std::size_t>(axis)], face, 1e-15) << names[k];
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    const double cu = u == 2 ? 0.5 * side : 0, cw = w == 2 ? 0.5 * side : 0;
    const auto inside = [&](double pu, double pw) {
      double sign = 0;
      for (std::size_t e = 0; e < 3; ++e) {
        const auto& a = vertices[e];
        const auto& b = vertices[(e + 1) % 3];
        const double cross = (b[u] - a[u]) * (pw - a[w]) - (b[w] - a[w]) * (pu - a[u]);
        if (sign == 0) sign = cross;
        if (cross * sign < 0) return false;
      }
      return true;
    };
    for (double su : {-0.6, 0.6})
      for (double sw : {-0.6, 0.6}) EXPECT_TRUE(inside(cu + su * side, cw + sw * side)) << names[k];
  }
  // Contacts: friction between grains only, k_n and k_t on every pair, the damping of the
  // native run (grains at m* of two mean grains, walls at m* of one).
  EXPECT_EQ(numbers_after(deck, "fix m3 all property/global coefficientFriction peratomtypepair"), (std::vector<double>{2, 0.5, 0, 0, 0}));
  EXPECT_EQ(numbers_after(deck, "fix k1 all property/global kn peratomtypepair"), (std::vector<double>{2, 9e3, 9e3, 9e3, 9e3}));
  EXPECT_EQ(numbers_after(deck, "fix k2 all property/global kt peratomtypepair"), (std::vector<double>{2, 3.6e3, 3.6e3, 3.6e3, 3.6e3}));
  const double m = t.specimen.density_kg_m3 * 4.0 / 3.0 * pi * std::pow(t.specimen.mean_radius_m, 3);
  const PairCoefficients grains = linear_pair({9e3, 3.6e3, 0.3, 0.5, 0.5 * m}), walls = linear_pair({9e3, 3.6e3, 0.3, 0, m});
  const std::vector<double> gamma = numbers_after(deck, "fix k3 all property/global gamman peratomtypepair");
  ASSERT_EQ(gamma.size(), 5u);
  EXPECT_DOUBLE_EQ(gamma[1], grains.linear_normal_damping_per_s);
  EXPECT_DOUBLE_EQ(gamma[2], walls.linear_normal_damping_per_s);
  EXPECT_DOUBLE_EQ(numbers_after(deck, "timestep").at(0), triaxial_timestep_s(t));
  // The loading: the top wall at the loading speed for the travel to loading_strain of the
  // start's height; a row about every 1/400 of it.
  const liggghts::TriaxialDeckSteps steps = liggghts::triaxial_deck_steps(t, start);
  const double travel = t.protocol.loading_strain * contact_strain_scale(t) * side;
  EXPECT_EQ(steps.loading, std::lround(travel / (load * triaxial_timestep_s(t))));
  EXPECT_EQ(steps.sample_every, steps.loading / 400);
  EXPECT_NE(deck.find(fmt::format("run {} pre no post no\n", steps.loading)), std::string::npos);
  EXPECT_DOUBLE_EQ(numbers_after(deck, "fix_modify wzhi servo/ctrlParam").at(0), load / top);
  EXPECT_NE(deck.find("fix_modify wzlo servo/integrate stop\n"), std::string::npos);
  // The start: every grain, its diameter and place.
  const std::string& data = files.at("triaxial.data");
  EXPECT_NE(data.find("27 atoms\n"), std::string::npos);
  const std::vector<double> first = numbers_after(data, "1 1 ");
  ASSERT_EQ(first.size(), 5u);
  EXPECT_DOUBLE_EQ(first[0], 2 * start.spheres[0].radius_m);
  EXPECT_DOUBLE_EQ(first[2], start.spheres[0].x_m);
  EXPECT_DOUBLE_EQ(first[4], start.spheres[0].z_m);
  test_support::expect_config_error([&] { liggghts::write_triaxial_deck(t, TriaxialPacking{}); },
                                    "triaxial deck: the start holds no grains");
}

// A row: step, lx, ly, lz, six wall stresses, contacts, unbalanced force, overlap.
std::vector<double> row(double step, double lx, double ly, double lz, double sx, double sy, double sz, double overlap) {
  return {step, lx, ly, lz, sx - 100, sx + 100, sy - 50, sy + 50, sz - 10, sz + 10, 40, 1e-4, overlap};
}

TEST(LiggghtsTriaxialOutput, TheSeriesRunsFromTheIsotropicStateToTheLoadingStrain) {
  TriaxialTest t = ci_test(0.5);
  const TriaxialPacking start = lattice(t, 3);  // 27 grains of 1 mm
  const double scale = contact_strain_scale(t), end = t.protocol.loading_strain * scale;
  const double l0 = 6e-3;
  liggghts::TriaxialOutputs o;
  o.log_name = "log";
  o.series_name = "series";
  o.isotropic = row(1000, l0, l0, l0, 1e5, 1e5, 1e5, 2e-5);
  o.loading = {row(800, 7e-3, 7e-3, 7e-3, 5e4, 5e4, 5e4, 1e-5),  // before the isotropic state: not a sample
               row(1100, l0 * (1 + 1e-4), l0 * (1 + 2e-4), l0 * (1 - 0.5 * end), 1e5, 1e5, 1.1e5, 3e-5),
               row(1200, l0 * (1 + 2e-4), l0 * (1 + 4e-4), l0 * (1 - end), 1e5, 1.01e5, 1.2e5, 5e-5),
               row(1300, l0, l0, l0 * (1 - 2 * end), 1e5, 1e5, 1.3e5, 9e-5)};  // past the end: not read
  const auto r = liggghts::triaxial_result_from_outputs(t, start, o);
  ASSERT_TRUE(r) << r.error().message;
  ASSERT_EQ(r->loading.size(), 3u);
  EXPECT_EQ(r->compaction_steps, 1000u);
  EXPECT_EQ(r->loading_steps, 200u);
  EXPECT_NEAR(r->loading.axial_strain[1], 0.5 * end, 1e-15);
  EXPECT_NEAR(r->loading.axial_strain[2], end, 1e-15);
  EXPECT_NEAR(r->loading.lateral_strain_x[2], -2e-4, 1e-15);  // expansion is negative
  EXPECT_NEAR(r->loading.lateral_strain_y[2], -4e-4, 1e-15);
  // Stresses are the means of opposite walls.
  EXPECT_DOUBLE_EQ(r->loading.axial_stress_pa[2], 1.2e5);
  EXPECT_DOUBLE_EQ(r->loading.lateral_stress_y_pa[2], 1.01e5);
  const TriaxialState& iso = r->isotropic;
  EXPECT_DOUBLE_EQ(iso.volume_m3, l0 * l0 * l0);
  EXPECT_NEAR(iso.solid_fraction, 27 * 4.0 / 3.0 * pi * 1e-9 / (l0 * l0 * l0), 1e-12);
  EXPECT_EQ(iso.contacts, 40u);
  EXPECT_DOUBLE_EQ(iso.coordination, 80.0 / 27);
  EXPECT_DOUBLE_EQ(iso.wall_stress_pa[0], 1e5);
  EXPECT_DOUBLE_EQ(r->max_overlap_ratio, 5e-5 / 1e-3);  // the rows read, over the smallest radius
  // A loading cut short, a malformed row and the log's two failures, each named.
  liggghts::TriaxialOutputs short_run = o;
  short_run.loading.resize(2);
  EXPECT_EQ(liggghts::triaxial_result_from_outputs(t, start, short_run).error().message,
            fmt::format("series: the loading ends at axial strain {:.4g}, short of loading_strain {:.4g} (the run was cut short)",
                        0.5 * end, end));
  liggghts::TriaxialOutputs bad_row = o;
  bad_row.loading[1].pop_back();
  EXPECT_EQ(liggghts::triaxial_result_from_outputs(t, start, bad_row).error().message, "series: a row of 12 numbers, not 13");
  const auto no_equilibrium = liggghts::triaxial_isotropic_row("step\nGRAINCAL_TRIAXIAL_NO_EQUILIBRIUM\n", "log.liggghts");
  EXPECT_EQ(no_equilibrium.error().kind, Failure::Kind::engine_error);
  EXPECT_EQ(no_equilibrium.error().message, "log.liggghts: the servo walls found no isotropic equilibrium within 20 million steps");
  EXPECT_EQ(liggghts::triaxial_isotropic_row("ERROR: lost atoms\n", "log.liggghts").error().message,
            "log.liggghts: no GRAINCAL_TRIAXIAL_ISOTROPIC line (the run ended before the isotropic state)");
  EXPECT_EQ(liggghts::triaxial_isotropic_row("GRAINCAL_TRIAXIAL_ISOTROPIC 1 2 3\n", "log.liggghts").error().message,
            "log.liggghts: the GRAINCAL_TRIAXIAL_ISOTROPIC line holds 3 numbers, not 13: 'GRAINCAL_TRIAXIAL_ISOTROPIC 1 2 3'");
  const auto good = liggghts::triaxial_isotropic_row(
      "print \"GRAINCAL_TRIAXIAL_ISOTROPIC ${step}\"\nGRAINCAL_TRIAXIAL_ISOTROPIC 1 2 3 4 5 6 7 8 9 10 11 12 13\n", "log");
  ASSERT_TRUE(good) << good.error().message;
  EXPECT_EQ(good->at(12), 13);
}

TEST(LiggghtsTriaxial, ASimpleCubicLatticeHasTheModulusOfItsSpringColumns) {
  // tests/common/triaxial_specimens.hpp: springs in series, in closed form, as the native test.
  const int n = 4;
  const TriaxialTest t = test_support::lattice_test(n);
  const liggghts::LiggghtsEngine engine({});
  const fs::path dir = scratch("lattice");
  const auto result = engine.run_triaxial(t, lattice(t, n), dir);
  ASSERT_TRUE(result) << result.error().message;
  const TriaxialState& iso = result->isotropic;
  const InitialSlopes slopes = slopes_of(t, *result);
  const ElasticConstants expected = test_support::lattice_constants(t, n, iso.volume_m3);
  fmt::print("LIGGGHTS lattice: E {:.6g} Pa against {:.6g} Pa, nu {:.5f} against {:.5f}, {} points, steps {} + {}, {:.1f} s\n",
             slopes.youngs_modulus_pa, expected.youngs_modulus_pa, slopes.poisson_ratio, expected.poisson_ratio, slopes.points,
             result->compaction_steps, result->loading_steps, result->wall_time_s);
  EXPECT_EQ(iso.contacts, static_cast<std::size_t>(3 * n * n * (n - 1)));
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(iso.wall_stress_pa[k] / t.protocol.confining_pressure_pa, 1, t.numerics.stress_tolerance);
  // The native test's bars (the rate's share 1e-4, the rest second order in the contact strain).
  EXPECT_NEAR(slopes.youngs_modulus_pa / expected.youngs_modulus_pa, 1, 1e-3);
  EXPECT_NEAR(slopes.poisson_ratio, expected.poisson_ratio, 0.002);
  if (!::testing::Test::HasFailure()) fs::remove_all(dir);
}

TEST(LiggghtsTriaxial, RandomSpecimensMatchTheNativeRunsFromTheSameJammedGas) {
  // Both engines from native::jammed_gas at rest, two packing seeds at k_t / k_n = 0.2 and 1.
  std::map<double, std::vector<InitialSlopes>> liggghts_slopes;
  const liggghts::LiggghtsEngine engine({});
  for (double ratio : {0.2, 1.0})
    for (std::uint32_t seed : {1u, 2u}) {
      TriaxialTest t = ci_test(ratio);
      t.packing_seed = seed;
      const TriaxialPacking start = native::jammed_gas(t);
      const TriaxialResult native_result = native::run_triaxial(t, {}, {}, &start);
      const fs::path dir = scratch(fmt::format("random_{}_{}", ratio, seed));
      const auto result = engine.run_triaxial(t, start, dir);
      ASSERT_TRUE(result) << result.error().message;
      const InitialSlopes a = slopes_of(t, native_result), b = slopes_of(t, *result);
      const TriaxialState &na = native_result.isotropic, &li = result->isotropic;
      const double p = t.protocol.confining_pressure_pa, scale = contact_strain_scale(t);
      double lateral_off = 0;  // the largest lateral stress error over the slopes' window
      for (std::size_t k = 0; k < result->loading.size(); ++k)
        if (result->loading.axial_strain[k] <= t.protocol.strain_window * scale)
          for (double s : {result->loading.lateral_stress_x_pa[k], result->loading.lateral_stress_y_pa[k]})
            lateral_off = std::max(lateral_off, std::fabs(s - p) / p);
      fmt::print("ratio {} seed {}: native phi {:.4f} Z {:.3f} E {:.4g} nu {:.4f} | LIGGGHTS phi {:.4f} Z {:.3f} E {:.4g} nu {:.4f}, "
                 "lateral stress within {:.2f} % of p in the window, overlap {:.3f}, steps {} + {} ({:.1f} s)\n",
                 ratio, seed, na.solid_fraction, na.coordination, a.youngs_modulus_pa, a.poisson_ratio, li.solid_fraction,
                 li.coordination, b.youngs_modulus_pa, b.poisson_ratio, 100 * lateral_off, result->max_overlap_ratio,
                 result->compaction_steps, result->loading_steps, result->wall_time_s);
      // The isotropic state holds the servo's tolerances, and the lateral walls keep the
      // pressure through the window to within the servo's proportional band.
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(li.wall_stress_pa[k] / p, 1, t.numerics.stress_tolerance);
      EXPECT_LT(li.unbalanced_force_ratio, t.numerics.unbalanced_force_tolerance);
      EXPECT_LT(lateral_off, t.numerics.servo_band);
      // The same grains from the same start: measured here within 4 % in E, 0.01 in nu and
      // 0.09 in Z. The bars are the chaos of two paths of one engine: the native run from rest
      // and from the moving gas (seeds 1-6 at 0.2, 0.5 and 1, measured at the commit that adds
      // this test) differ by up to 20 % in E and 0.04 in nu.
      EXPECT_NEAR(li.coordination, na.coordination, 0.15);
      EXPECT_NEAR(b.youngs_modulus_pa / a.youngs_modulus_pa, 1, 0.2);
      EXPECT_NEAR(b.poisson_ratio, a.poisson_ratio, 0.04);
      liggghts_slopes[ratio].push_back(b);
      if (!::testing::Test::HasFailure()) fs::remove_all(dir);
    }
  // The formulas' trend on LIGGGHTS too: stiffer tangential springs, a stiffer assembly that
  // expands less (the native test's bars).
  const auto mean = [](const std::vector<InitialSlopes>& v, double InitialSlopes::*field) {
    double sum = 0;
    for (const InitialSlopes& s : v) sum += s.*field;
    return sum / static_cast<double>(v.size());
  };
  EXPECT_GT(mean(liggghts_slopes[1.0], &InitialSlopes::youngs_modulus_pa), 1.3 * mean(liggghts_slopes[0.2], &InitialSlopes::youngs_modulus_pa));
  EXPECT_LT(mean(liggghts_slopes[1.0], &InitialSlopes::poisson_ratio), mean(liggghts_slopes[0.2], &InitialSlopes::poisson_ratio) - 0.05);
}

}  // namespace
