// The LIGGGHTS compression deck's optional VTK frames (Numerics::vtk_output): the deck text
// carries the dump only when asked, and a LIGGGHTS run of the same dump commands writes
// XML PolyData that VTK's own reader reads back with positions, radius, velocity, omega,
// force and coordination.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <filesystem>
#include <string>

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "liggghts/deck_writer.hpp"
#include "liggghts/impact_deck.hpp"
#include "runner/process.hpp"
#include "verify/impact_golden.hpp"

using namespace graincal;

namespace {

Scenario tiny() {
  Scenario s;
  s.material.particle = {"grain", 11e6, 0.4, 759};
  s.material.wall = {"steel", 79e9, 0.3, 7850};
  s.fill_material = s.material;
  s.sizes = {{0.004}, {1.0}};
  return s;
}

}  // namespace

TEST(LiggghtsVtk, CompressionDeckDumpsOnlyWhenAsked) {
  Scenario s = tiny();
  Packing p;
  p.spheres.push_back({0, 0, 0.004, 0.004, 759});
  EXPECT_EQ(liggghts::write_compression_deck(s, p).at(liggghts::kDeckName).find("custom/vtk"), std::string::npos);
  s.numerics.vtk_output = true;
  const std::string deck = liggghts::write_compression_deck(s, p).at(liggghts::kDeckName);
  EXPECT_NE(deck.find("custom/vtk"), std::string::npos);
  EXPECT_NE(deck.find("c_coord"), std::string::npos);
}

TEST(LiggghtsVtk, FramesReadBackWithVtk) {
  if (std::system("command -v liggghts > /dev/null 2>&1") != 0) GTEST_SKIP() << "liggghts is not installed";
  // Two spheres in head-on contact (a golden case), with the compression deck's VTK dump.
  const auto gc = verify::load_golden_case(verify::golden_impact_dir() / "elastic_normal_sphere_sphere.toml");
  auto deck = liggghts::write_impact_deck(gc.input);
  std::string& text = deck.files.at(liggghts::kDeckName);
  const std::string run = "run " + std::to_string(deck.steps);
  text.insert(text.find(run), liggghts::vtk_dump_commands(1000));
  const auto dir = std::filesystem::temp_directory_path() / "graincal_liggghts_vtk";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  for (const auto& [name, body] : deck.files) std::ofstream(dir / name) << body;
  const ProcessOutcome out = run_process({{"liggghts", "-in", liggghts::kDeckName, "-log", "log.liggghts"},
                                          dir, dir / "screen.txt", 60, {}});
  ASSERT_EQ(out.exit_code, 0) << "see " << dir;
  // Step 1000 is mid-contact (the contact lasts 2000 steps): both spheres overlap.
  const auto file = dir / liggghts::kVtkDir / "particles_1000.vtp";
  ASSERT_TRUE(std::filesystem::exists(file)) << file;
  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(file.string().c_str());
  reader->Update();
  vtkPolyData* d = reader->GetOutput();
  ASSERT_EQ(d->GetNumberOfPoints(), 2);
  vtkPointData* pd = d->GetPointData();
  std::string names;
  for (int k = 0; k < pd->GetNumberOfArrays(); ++k) names += std::string(pd->GetArrayName(k)) + " ";
  for (const char* name : {"radius", "v", "omega", "f", "c_coord"})
    ASSERT_NE(pd->GetArray(name), nullptr) << name << " missing; arrays: " << names;
  EXPECT_DOUBLE_EQ(pd->GetArray("radius")->GetTuple1(0), 0.01);
  EXPECT_EQ(pd->GetArray("v")->GetNumberOfComponents(), 3);
  // Mid-contact the spheres push each other apart: equal and opposite vertical forces.
  const double f0 = pd->GetArray("f")->GetComponent(0, 2), f1 = pd->GetArray("f")->GetComponent(1, 2);
  EXPECT_GT(std::fabs(f0), 0.0);
  EXPECT_NEAR(f0, -f1, 1e-9 * std::fabs(f0));
  EXPECT_EQ(pd->GetArray("c_coord")->GetTuple1(0), 1.0);
  // Positions are the points: the upper sphere is above the lower one.
  double a[3], b[3];
  d->GetPoint(0, a);
  d->GetPoint(1, b);
  EXPECT_GT(std::fabs(a[2] - b[2]), 0.0);
}
