// The dryer channel (core/dryer.hpp, core/flow_record.hpp, native/dryer.hpp) against hand
// calculations: the flow observables of grains on known paths, a pair and a baffle across the
// period, a baffle's face and edge against Hertz, free fall through the period, the momentum
// balance of a CI-scale channel, and the job file's errors.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkXMLImageDataReader.h>

#include "core/flow_record.hpp"
#include "core/pair_coefficients.hpp"
#include "io/config.hpp"
#include "io/dryer_job.hpp"
#include "native/dryer.hpp"
#include "native/pair_kernel.hpp"
#include "native/simulation.hpp"
#include "study/dryer_sweep.hpp"
#include "../common/ci_dryer.hpp"
#include "../common/expect_config_error.hpp"

using namespace graincal;
using namespace graincal::native;
using graincal::test_support::expect_config_error;

namespace {

namespace fs = std::filesystem;
const fs::path kSource = GRAINCAL_SOURCE_DIR;

// Four grains on known paths, sampled every 10 ms for 1 s in a period of 0.1 m:
//  0: falls at 0.5 m/s from z = 0.095 (crosses the levels 0, -0.1, ... at 0.19, 0.39, ... s),
//  1: falls at 0.25 m/s from z = 0.055 (crosses at 0.22 and 0.62 s),
//  2: rests at z = 0.03 (a dead grain),
//  3: rattles across z = 0 (+-0.5 mm each sample, even samples above): one crossing, no
//     passage, and no net flow.
TEST(FlowRecord, GrainsOnKnownPathsGiveTheHandCalculatedObservables) {
  FlowRecordSettings s;
  s.period_m = 0.1;
  s.width_m = 0.05;
  s.depth_m = 0.01;
  s.bin_size_m = 0.01;
  s.grain_mass_kg = 1e-4;
  s.grain_volume_m3 = 1e-7;
  s.dead_zone_interval_s = 0.1;
  s.dead_speed_fraction = 0.1;
  FlowRecord record(s);
  for (int k = 0; k <= 100; ++k) {
    const double t = 0.01 * k;
    const std::vector<Vec3> position{{0.005, 0.005, 0.095 - 0.5 * t},
                                     {0.025, 0.005, 0.055 - 0.25 * t},
                                     {0.045, 0.005, 0.03},
                                     {0.035, 0.005, k % 2 == 0 ? 0.0005 : -0.0005}};
    const std::vector<Vec3> velocity{{0, 0, -0.5}, {0, 0, -0.25}, {}, {}};
    record.add(t, position, velocity);
  }
  DryerResult r;
  record.summarise(r);
  // Momentum: m (0.5 + 0.25) / H; counted: 5 + 2 crossings in 1 s. Rounding only.
  EXPECT_NEAR(r.mass_flow_kg_s, 1e-4 * 0.75 / 0.1, 1e-15);
  EXPECT_NEAR(r.mass_flow_first_half_kg_s, 7.5e-4, 1e-15);
  EXPECT_NEAR(r.mass_flow_second_half_kg_s, 7.5e-4, 1e-15);
  EXPECT_NEAR(r.mass_flow_counted_kg_s, 7e-4, 1e-15);
  // Transits 0.2 s (four, grain 0) and 0.4 s (grain 1); linear paths interpolate exactly.
  EXPECT_EQ(r.transit.passages, 5u);
  EXPECT_EQ(r.transit.grains_without_passage, 2u);
  EXPECT_NEAR(r.transit.mean_s, 0.24, 1e-12);
  EXPECT_NEAR(r.transit.sd_s, std::sqrt(0.008), 1e-12);
  EXPECT_NEAR(r.transit.p10_s, 0.2, 1e-12);
  EXPECT_NEAR(r.transit.p50_s, 0.2, 1e-12);
  EXPECT_NEAR(r.transit.p90_s, 0.32, 1e-12);  // rank 3.6 of [0.2, 0.2, 0.2, 0.2, 0.4]
  // Every interval: speeds 0.5, 0.25, 0, 0 (the rattler is back where it was), mean 0.1875;
  // grains 2 and 3 below a tenth of it.
  EXPECT_NEAR(r.mean_grain_speed_m_s, 0.1875, 1e-12);
  EXPECT_DOUBLE_EQ(r.dead_zone_fraction, 0.5);
  // The field: 5 x 10 bins; grain 2's bin holds one grain volume in 1e-6 m3 every sample;
  // every bin of column 0 that grain 0 visits moves at its speed.
  const FlowField& f = r.field;
  ASSERT_EQ(f.nx, 5u);
  ASSERT_EQ(f.nz, 10u);
  EXPECT_NEAR(f.solid_fraction[3 * 5 + 4], 0.1, 1e-12);
  EXPECT_EQ(f.velocity_z_m_s[3 * 5 + 4], 0.0);
  EXPECT_NEAR(f.mean_grain_speed_m_s[3 * 5 + 4], 0.0, 1e-15);
  for (std::size_t iz = 0; iz < f.nz; ++iz) {
    ASSERT_GT(f.solid_fraction[iz * 5], 0) << iz;
    EXPECT_DOUBLE_EQ(f.velocity_z_m_s[iz * 5], -0.5) << iz;
  }
}

PairCoefficients wheat_pair(double friction) {
  const MaterialSet m = load_material_file(kSource / "data/materials/wheat.toml");
  ElasticMaterial soft = m.particle;
  soft.shear_modulus_pa *= 0.01;
  return mix_pair(soft, soft, {0.5, friction, 0.01});
}

// Two spheres 1.5 mm apart across the period's boundary push each other apart as they would
// 1.5 mm apart anywhere (the image's separation rounds differently: 1e-12 of the force).
TEST(PeriodicPairList, PairAcrossThePeriodFeelsTheForceOfItsImage) {
  const double period = 0.02, r = 1e-3;
  auto force_on_first = [&](double z_second, bool periodic) {
    Simulation sim(1e-6, 0.4 * r);
    sim.gravity_z_m_s2 = 0;
    sim.particle_particle = wheat_pair(0.3);
    sim.particles.add({0.01, 0.01, 0.0005}, r, 1430);
    sim.particles.add({0.0102, 0.01, z_second}, r, 1430);
    sim.particles.set_vel(1, {0, 0, 0.01});
    if (periodic) sim.set_periodic_z(0, period);
    sim.compute_forces();
    return sim.particles.force(0);
  };
  const Vec3 across = force_on_first(period - 0.001, true), plain = force_on_first(-0.001, false);
  EXPECT_GT(plain.z, 0);
  EXPECT_NEAR(across.x, plain.x, 1e-12 * norm(plain));
  EXPECT_NEAR(across.z, plain.z, 1e-12 * norm(plain));
}

// The batched pair loop gives the plain loop's bits on a periodic box too.
TEST(PeriodicPairList, BatchedPassesMatchThePlainLoopBitForBit) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Particles p;
  for (int i = 0; i < 1500; ++i) {
    p.add({0.03 * u(rng), 0.03 * u(rng), 0.03 * u(rng)}, 1e-3 * (0.8 + 0.4 * u(rng)), 1430);
    p.set_vel(p.size() - 1, {u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5});
  }
  NeighborList a(2e-4), b(2e-4);
  a.set_periodic_z(0, 0.03);
  b.set_periodic_z(0, 0.03);
  a.build(p);
  b.build(p);
  std::size_t across = 0;
  for (double s : a.shift_z) across += s != 0;
  ASSERT_GT(across, 10u);  // pairs found through the boundary
  Particles pa = p, pb = p;
  PairForceScratch scratch;
  const PairCoefficients c = wheat_pair(0.5);
  for (int step = 0; step < 3; ++step) {
    for (Particles* q : {&pa, &pb})
      for (auto* v : {&q->fx, &q->fy, &q->fz, &q->tx, &q->ty, &q->tz}) std::fill(v->begin(), v->end(), 0.0);
    add_pair_forces(c, 1e-6, pa, a, scratch, 2);
    add_pair_forces_plain(c, 1e-6, pb, b);
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(pa.fx[i], pb.fx[i]) << i;
      ASSERT_EQ(pa.fz[i], pb.fz[i]) << i;
      ASSERT_EQ(pa.ty[i], pb.ty[i]) << i;
    }
  }
}

TEST(PeriodicPairList, APeriodBelowThreeCellsIsRefused) {
  Particles p;
  p.add({0, 0, 0}, 1e-3, 1000);
  NeighborList list(1e-3);
  list.set_periodic_z(0, 0.008);
  expect_config_error([&] { list.build(p); },
                      "a periodic length of 0.008 m holds fewer than three neighbour cells of 0.003 m (2 r_max + skin)");
}

// A sphere at rest pressed delta into a baffle's face, past its tip, and through the period:
// the static Hertz force of a sphere on a plane, 4/3 E* sqrt(r) delta^1.5, along the face's
// normal, or along the baffle's direction from the tip.
TEST(StripWall, FaceEdgeAndPeriodicImageGiveTheHertzForce) {
  const double r = 1.6e-3, delta = 2e-5, angle = std::numbers::pi / 4;
  const PairCoefficients c = wheat_pair(0.3);
  const double hertz = 4.0 / 3.0 * c.youngs_eff_pa * std::sqrt(r) * std::pow(delta, 1.5);
  const Vec3 root{0, 0, 0.005}, along{std::cos(angle), 0, -std::sin(angle)};
  const Vec3 tip = root + 0.02 * along, up{std::sin(angle), 0, std::cos(angle)};  // the upper face's normal
  auto strip_force = [&](Vec3 centre, double period) {
    Simulation sim(1e-6, 0.4 * r);
    sim.gravity_z_m_s2 = 0;
    sim.particle_particle = c;
    sim.strip_walls.push_back({root.x, root.z, tip.x, tip.z, c});
    sim.particles.add(centre, r, 1430);
    if (period > 0) sim.set_periodic_z(0, period);
    sim.compute_forces();
    EXPECT_EQ(norm(sim.particles.force(0) - sim.loads().strip_n[0]), 0.0);
    return sim.loads().strip_n[0];
  };
  const Vec3 face_centre = root + 0.01 * along + (r - delta) * up;
  const Vec3 face = strip_force(face_centre, 0);
  EXPECT_NEAR(norm(face), hertz, 1e-9 * hertz);
  EXPECT_NEAR(dot(face, up), hertz, 1e-9 * hertz);
  const Vec3 edge = strip_force(tip + (r - delta) * along, 0);
  EXPECT_NEAR(dot(edge, along), hertz, 1e-9 * hertz);
  EXPECT_NEAR(norm(edge), hertz, 1e-9 * hertz);
  // The same contact one period up (period 0.05 m): the strip meets the image below.
  const Vec3 image = strip_force(face_centre + Vec3{0, 0, 0.05}, 0.05);
  EXPECT_NEAR(dot(image, up), hertz, 1e-6 * hertz);
  // Out of reach: no force.
  EXPECT_EQ(norm(strip_force(face_centre + Vec3{0, 0, 1e-3}, 0)), 0.0);
}

// A 3-sphere grain falling freely through a period of 30 mm for 0.1 s: velocity Verlet is
// exact for constant acceleration (z = z0 - g t^2 / 2 to rounding), and the period's images
// count the periods it has fallen through.
TEST(PeriodicChannel, FreeFallThroughThePeriodKeepsItsUnwrappedPath) {
  const double r = 1.6e-3, period = 0.03, dt = 1e-5, z0 = 0.02;
  Simulation sim(dt, 0.4 * r);
  sim.particle_particle = wheat_pair(0.3);
  const MassProperties props = three_sphere_row_properties(r, 2.0, 1430);
  add_rigid_body(sim.bodies, sim.particles, {0.01, 0.01, z0}, {}, three_sphere_row_offsets(r, 2.0), r, props);
  sim.set_periodic_z(0, period);
  sim.compute_forces();
  const int steps = 10000;
  for (int k = 0; k < steps; ++k) sim.step();
  const double t = steps * dt;
  const double unwrapped = sim.bodies.position_m[0].z + static_cast<double>(sim.periodic_images()[0]) * period;
  EXPECT_NEAR(unwrapped, z0 - 0.5 * 9.81 * t * t, 1e-12);
  EXPECT_EQ(sim.periodic_images()[0], -1);  // fallen 49 mm from 20 mm: one period
  EXPECT_GE(sim.bodies.position_m[0].z, -0.5 * 0.4 * r);  // back in the period (to half a skin)
}

using test_scenarios::ci_dryer;

// A CI-scale channel (about 150 grains, one baffle): the momentum balance of the window holds
// to rounding (walls' impulses - weight x window = the change of momentum; the trapezoid of
// velocity Verlet's half kicks, pair forces cancelling to rounding: 1e-9 of the weight's
// impulse), the weight is carried by the baffle and the steel wall, not the frictionless
// walls, and rough walls and grains flow less than smooth ones.
TEST(DryerChannel, CiScaleChannelBalancesMomentumAndRoughnessSlowsTheFlow) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("graincal_dryer_{}", ::getpid());
  fs::remove_all(dir);
  const DryerResult smooth = run_dryer(ci_dryer(0.1, 0.1), dir);
  const DryerResult rough = run_dryer(ci_dryer(0.9, 0.9), {});
  for (const DryerResult* r : {&smooth, &rough}) {
    ASSERT_GT(r->grain_count, 80u);
    EXPECT_NEAR(r->weight_n, static_cast<double>(r->grain_count) * r->grain_mass_kg * 9.81, 1e-12 * r->weight_n);
    const double walls = r->steel_wall_force_z_n + r->baffle_force_z_n + r->smooth_wall_force_z_n;
    EXPECT_NEAR((walls - r->weight_n) * r->window_s, r->momentum_change_z_kg_m_s, 1e-9 * r->weight_n * r->window_s);
    EXPECT_GT(r->baffle_force_z_n, 0);
    EXPECT_LT(std::fabs(r->smooth_wall_force_z_n), 0.05 * r->weight_n);  // damping only
    EXPECT_LT(r->max_overlap_ratio, 0.2);
    EXPECT_NEAR(r->window_s, 0.3, 30 * r->timestep_s);  // 30 samples, each a whole number of steps
  }
  EXPECT_GT(smooth.mass_flow_kg_s, 0);
  EXPECT_LT(rough.mass_flow_kg_s, 0.8 * smooth.mass_flow_kg_s);
  EXPECT_GT(rough.dead_zone_fraction, smooth.dead_zone_fraction);
  // ParaView: the field reads back with the result's bins and velocities.
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((dir / "vtk" / "flow_field.vti").string().c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  int dims[3];
  image->GetDimensions(dims);
  EXPECT_EQ(dims[0], static_cast<int>(smooth.field.nx) + 1);
  EXPECT_EQ(dims[2], static_cast<int>(smooth.field.nz) + 1);
  vtkDataArray* v = image->GetCellData()->GetArray("velocity_m_s");
  ASSERT_NE(v, nullptr);
  const std::size_t b = smooth.field.nx * (smooth.field.nz / 2) + smooth.field.nx / 2;
  EXPECT_EQ(v->GetComponent(static_cast<vtkIdType>(b), 2), smooth.field.velocity_z_m_s[b]);
  EXPECT_TRUE(fs::exists(dir / "vtk" / "particles.pvd"));
  EXPECT_TRUE(fs::exists(dir / "vtk" / "channel.vtp"));
  fs::remove_all(dir);
}

TEST(DryerChannel, ImpossibleChannelsAreRefusedWithTheirField) {
  DryerTest t = ci_dryer(0.3, 0.3);
  t.channel.baffle_length_m = 0.03;
  expect_config_error([&] { run_dryer(t, {}); },
                      "dryer channel: [apparatus] baffle_length_m: the baffles reach x = 0.02121 m, leaving less than two "
                      "grain lengths of the 0.03 m width open");
}

fs::path write_job(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / fmt::format("graincal_dryer_job_{}", ::getpid());
  fs::create_directories(dir);
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file;
}

const std::string kJobHead = fmt::format("name = \"d\"\nmaterial = \"{}\"\n", (kSource / "data/materials/wheat.toml").string());

TEST(DryerJob, ErrorsNameFileLineAndField) {
  const fs::path a = write_job("a.toml", kJobHead + "[apparatus]\ntype = \"oedometer\"\n");
  expect_config_error([&] { load_dryer_job(a); },
                      a.string() + ":4: field 'apparatus.type': 'oedometer' is not an apparatus calib sweep runs (dryer_channel)");
  const fs::path b = write_job("b.toml", kJobHead + "[apparatus]\ntype = \"dryer_channel\"\nwidth_m = 0.05\nbaffle_length_m = 0.06\n");
  expect_config_error([&] { load_dryer_job(b); },
                      b.string() + ":6: field 'apparatus.baffle_length_m': the baffles reach x = 0.04243 m, leaving less "
                                   "than two grain lengths of the 0.05 m width open");
  const fs::path c = write_job("c.toml", kJobHead + "[apparatus]\ntype = \"dryer_channel\"\n[sweep]\ngrain_wall_friction = [0.1, 0.1]\n");
  expect_config_error([&] { load_dryer_job(c); }, c.string() + ":6: field 'sweep.grain_wall_friction': a value is listed twice");
  const fs::path d = write_job("d.toml", kJobHead + "[apparatus]\ntype = \"dryer_channel\"\n[flow]\nmeasure_s = 0.1\n");
  expect_config_error([&] { load_dryer_job(d); }, d.string() + ":6: field 'flow.measure_s': must cover two dead-zone intervals");
  fs::remove_all(a.parent_path());
}

TEST(DryerJob, TheBundledExampleIsThePapersGrid) {
  const DryerJob job = load_dryer_job(kSource / "data/examples/dryer/job.toml");
  EXPECT_EQ(job.wall_frictions.size() * job.particle_frictions.size(), 27u);
  EXPECT_EQ(job.base.material.particle.shear_modulus_pa, 3.58e8);
  EXPECT_FALSE(find_dryer_problem(job.base).has_value());
}

// Two cases kept in their folders: a second sweep reads both back without running them.
TEST(DryerSweep, ASecondSweepReusesTheKeptCases) {
  DryerJob job;
  job.name = "ci";
  job.run_dir = fs::temp_directory_path() / fmt::format("graincal_dryer_sweep_{}", ::getpid());
  fs::remove_all(job.run_dir);
  job.base = ci_dryer(0.3, 0.3);
  job.base.flow.settle_s = 0.15;
  job.base.flow.warm_up_s = 0;
  job.base.flow.measure_s = 0.2;
  job.wall_frictions = {0.2, 0.6};
  job.particle_frictions = {0.5};
  const DryerSweep first = run_dryer_sweep(job);
  ASSERT_EQ(first.simulated, 2u);
  ASSERT_EQ(first.failed, 0u);
  write_dryer_sweep_files(first);
  const DryerSweep second = run_dryer_sweep(job);
  EXPECT_EQ(second.reused, 2u);
  EXPECT_EQ(second.cases[1].result.mass_flow_kg_s, first.cases[1].result.mass_flow_kg_s);
  std::ifstream table(job.run_dir / "sweep_table.csv");
  std::string header, row;
  std::getline(table, header);
  std::getline(table, row);
  EXPECT_EQ(row.rfind("0.2,0.5,1,", 0), 0u) << row;
  fs::remove_all(job.run_dir);
}

}  // namespace
