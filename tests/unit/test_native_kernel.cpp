// The native kernel piece by piece: pair mixing, one contact against the LIGGGHTS formulas
// written out by hand, neighbour-list history, the dump reader and the VTK files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "core/error.hpp"
#include "native/contact.hpp"
#include "native/oedometer.hpp"
#include "native/simulation.hpp"
#include "native/vtk_output.hpp"

using namespace graincal;
using namespace graincal::native;

namespace {

const ElasticMaterial sunflower{"sunflower", 11e6, 0.4, 759};
const ElasticMaterial steel{"steel", 79e9, 0.3, 7850};

std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("graincal_native_" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace

TEST(NativeMixing, MatchesLiggghtsGlobalProperties) {
  const PairCoefficients c = mix_pair(sunflower, steel, {0.5, 0.3, 0.01});
  const double y1 = sunflower.youngs_modulus_pa(), y2 = steel.youngs_modulus_pa();
  // createYeff / createGeff / createBetaEff (global_properties.cpp), written out again.
  EXPECT_NEAR(c.youngs_eff_pa, 1 / ((1 - 0.16) / y1 + (1 - 0.09) / y2), 1e-6 * c.youngs_eff_pa);
  EXPECT_NEAR(c.shear_eff_pa, 1 / ((2 - 0.4) / 11e6 + (2 - 0.3) / 79e9), 1e-6 * c.shear_eff_pa);
  EXPECT_NEAR(c.beta, std::log(0.5) / std::sqrt(std::pow(std::log(0.5), 2) + std::numbers::pi * std::numbers::pi), 1e-12);
}

TEST(NativeMixing, RejectsWhatLiggghtsRejects) {
  EXPECT_THROW(mix_pair(sunflower, steel, {0.05, 0.3, 0}), ConfigError);  // e <= 0.05
  EXPECT_THROW(mix_pair(sunflower, steel, {1.1, 0.3, 0}), ConfigError);
  EXPECT_THROW(mix_pair({"x", 1e6, 0.6, 1000}, steel, {0.5, 0.3, 0}), ConfigError);
  EXPECT_THROW(mix_pair(sunflower, steel, {0.5, -0.1, 0}), ConfigError);
}

TEST(NativeContact, OneContactTermByTerm) {
  // Two spheres, overlapping, approaching and shearing; one call against hand formulas.
  const PairCoefficients c = mix_pair(sunflower, sunflower, {0.5, 0.3, 0.02});
  ContactInput in;
  in.en = {0, 0, 1};
  in.overlap_m = 1e-5;
  in.reff_m = 2e-3;
  in.meff_kg = 1e-4;
  in.cri_m = in.crj_m = 4e-3 - 0.5e-5;
  in.v_rel_m_s = {0.01, 0, -0.02};
  in.omega_i = {0, 2, 0};
  in.omega_j = {0, -1, 0};
  const double dt = 1e-5;
  Vec3 shear{};
  const ContactOutput out = resolve_contact(c, in, dt, shear);

  const double sq = std::sqrt(in.reff_m * in.overlap_m);
  const double kn = 4.0 / 3 * c.youngs_eff_pa * sq, sn = 2 * c.youngs_eff_pa * sq, kt = 8 * c.shear_eff_pa * sq;
  const double gn = -2 * std::sqrt(5.0 / 6) * c.beta * std::sqrt(sn * in.meff_kg);
  const double gt = -2 * std::sqrt(5.0 / 6) * c.beta * std::sqrt(kt * in.meff_kg);
  const double fn = kn * in.overlap_m - gn * (-0.02);
  EXPECT_NEAR(out.fn_n, fn, 1e-12 * std::fabs(fn));
  // vtr_x = vt_x + (e_n x (cri w_i + crj w_j))_x = 0.01 - cri (2 - 1)
  const double vtr = 0.01 - in.cri_m * 1.0;
  const double ft_spring = -kt * vtr * dt;
  ASSERT_LT(std::fabs(ft_spring), 0.3 * fn);  // below the cap: spring + damping
  EXPECT_NEAR(out.force_i.x, ft_spring - gt * vtr, 1e-12);
  EXPECT_NEAR(shear.x, vtr * dt, 1e-18);
  // torque_i = -cri (e_n x Ft) - roll, roll = mu_r kn delta R* (w_i - w_j)/|w_i - w_j|
  const double roll_y = 0.02 * kn * in.overlap_m * in.reff_m;
  EXPECT_NEAR(out.torque_i.y, -in.cri_m * out.force_i.x - roll_y, 1e-15);
  EXPECT_NEAR(out.torque_j.y, -in.crj_m * out.force_i.x + roll_y, 1e-15);
}

TEST(NativeContact, CoulombCapShortensTheSpring) {
  const PairCoefficients c = mix_pair(sunflower, sunflower, {0.5, 0.3, 0});
  ContactInput in{{0, 0, 1}, 1e-5, 2e-3, 1e-4, 4e-3, 4e-3, {1.0, 0, 0}, {}, {}};
  Vec3 shear{};
  const ContactOutput out = resolve_contact(c, in, 1e-3, shear);  // a long slide in one step
  EXPECT_NEAR(std::fabs(out.force_i.x), 0.3 * std::fabs(out.fn_n), 1e-12);
  const double kt = 8 * c.shear_eff_pa * std::sqrt(2e-3 * 1e-5);
  EXPECT_NEAR(shear.x, -out.force_i.x / kt, 1e-15);  // spring length now matches the cap
}

TEST(NativeNeighbors, HistorySurvivesRebuildAndRemoval) {
  Particles p;
  for (int i = 0; i < 4; ++i) p.add({0.0079 * i, 0, 0}, 0.004, 759);
  NeighborList nl(0.001);
  nl.build(p);
  ASSERT_EQ(nl.partner.size(), 3u);  // chain 0-1, 1-2, 2-3
  for (std::size_t k = 0; k < 3; ++k) nl.shear_x[k] = static_cast<double>(k + 1);
  p.x[3] += 0.0008;  // beyond skin/2: a rebuild is due
  ASSERT_TRUE(nl.needs_rebuild(p));
  nl.build(p);
  EXPECT_EQ(nl.shear_x[2], 3.0);
  nl.compact({1, 0, 1, 1});  // remove particle 1: pair 2-3 (now 1-2) keeps its history
  p.compact({1, 0, 1, 1});
  nl.build(p);
  ASSERT_EQ(nl.partner.size(), 1u);
  EXPECT_EQ(nl.partner[0], 2u);
  EXPECT_EQ(nl.shear_x[0], 3.0);
}

TEST(NativeDump, ReadsLastSnapshotByColumnName) {
  const auto file = temp_dir("dump") / "packing.dump";
  std::ofstream(file) << "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\n"
                         "ITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n"
                         "ITEM: ATOMS id type x y z radius\n1 1 9 9 9 9\n"
                         "ITEM: TIMESTEP\n100\nITEM: NUMBER OF ATOMS\n2\n"
                         "ITEM: BOX BOUNDS ff ff ff\n-1 1\n-1 1\n0 1\n"
                         "ITEM: ATOMS id radius type z y x\n"
                         "1 0.004 1 0.01 0.02 0.03\n2 0.0035 1 0.04 0.05 0.06\n";
  const auto s = read_liggghts_dump(file);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[1].x_m, 0.06);
  EXPECT_DOUBLE_EQ(s[1].z_m, 0.04);
  EXPECT_DOUBLE_EQ(s[0].radius_m, 0.004);
  std::ofstream(file) << "ITEM: ATOMS id type x y z\n1 1 0 0 0\n";
  EXPECT_THROW(read_liggghts_dump(file), ConfigError);
}

TEST(NativeVtk, ParticleAndGeometryFilesReadBack) {
  Simulation sim(1e-5, 1e-3);
  sim.particles.add({0, 0, 0.0039}, 0.004, 759);
  sim.particles.add({0, 0, 0.0115}, 0.004, 759);
  sim.particles.set_omega(1, {1, 2, 3});
  sim.particles.set_vel(0, {0.1, 0, 0});
  sim.particle_particle = mix_pair(sunflower, sunflower, {0.5, 0.3, 0});
  sim.base = PlaneWall{true, 0.0, 1.0, 0.0, mix_pair(sunflower, steel, {0.5, 0.3, 0})};
  sim.side = CylinderWall{true, 0.05, sim.base.coefficients};
  sim.piston = PlaneWall{true, 0.03, -1.0, 0.0, sim.base.coefficients};
  sim.compute_forces();
  const auto dir = temp_dir("vtk");
  write_particles_vtp(dir / "p.vtp", sim);
  write_geometry_vtp(dir / "g.vtp", sim, 0.08);

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName((dir / "p.vtp").string().c_str());
  reader->Update();
  vtkPolyData* d = reader->GetOutput();
  ASSERT_EQ(d->GetNumberOfPoints(), 2);
  EXPECT_NEAR(d->GetPoint(1)[2], 0.0115, 1e-15);
  vtkPointData* pd = d->GetPointData();
  ASSERT_NE(pd->GetArray("radius_m"), nullptr);
  EXPECT_DOUBLE_EQ(pd->GetArray("radius_m")->GetTuple1(0), 0.004);
  EXPECT_DOUBLE_EQ(pd->GetArray("angular_velocity_rad_s")->GetComponent(1, 2), 3.0);
  EXPECT_DOUBLE_EQ(pd->GetArray("velocity_m_s")->GetComponent(0, 0), 0.1);
  EXPECT_DOUBLE_EQ(pd->GetArray("force_n")->GetComponent(1, 2), sim.particles.fz[1]);
  // Particle 0 touches the base and particle 1: coordination 2; particle 1 only 0.
  EXPECT_EQ(pd->GetArray("coordination")->GetTuple1(0), 2.0);
  EXPECT_EQ(pd->GetArray("coordination")->GetTuple1(1), 1.0);

  vtkNew<vtkXMLPolyDataReader> geo;
  geo->SetFileName((dir / "g.vtp").string().c_str());
  geo->Update();
  vtkDataArray* part = geo->GetOutput()->GetCellData()->GetArray("part");
  ASSERT_NE(part, nullptr);
  ASSERT_EQ(geo->GetOutput()->GetNumberOfCells(), 1 + 64 + 1);  // base, side quads, piston
  EXPECT_EQ(part->GetTuple1(65), 2.0);
  double bounds[6];
  geo->GetOutput()->GetBounds(bounds);
  EXPECT_NEAR(bounds[1], 0.05, 1e-12);
  EXPECT_NEAR(bounds[5], 0.08, 1e-12);
}
