#include "native/vtk_output.hpp"

#include <cmath>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkXMLImageDataWriter.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataWriter.h>

namespace graincal::native {

namespace {

void write_polydata(const std::filesystem::path& file, vtkPolyData* data) {
  std::filesystem::create_directories(file.parent_path());
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(file.string().c_str());
  writer->SetInputData(data);
  writer->SetDataModeToBinary();
  if (writer->Write() != 1) throw std::runtime_error("cannot write " + file.string());
}

vtkNew<vtkDoubleArray> vector_array(const char* name, vtkIdType n) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  a->SetNumberOfTuples(n);
  return a;
}

}  // namespace

void write_particles_vtp(const std::filesystem::path& file, const Simulation& sim) {
  const Particles& p = sim.particles;
  const auto n = static_cast<vtkIdType>(p.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(n);
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkDoubleArray> radius;
  radius->SetName("radius_m");
  radius->SetNumberOfTuples(n);
  auto velocity = vector_array("velocity_m_s", n);
  auto omega = vector_array("angular_velocity_rad_s", n);
  auto force = vector_array("force_n", n);
  vtkNew<vtkIntArray> coordination;
  coordination->SetName("coordination");
  coordination->SetNumberOfTuples(n);
  const std::vector<int> z = sim.coordination();
  for (vtkIdType i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    points->SetPoint(i, p.x[k], p.y[k], p.z[k]);
    verts->InsertNextCell(1, &i);
    radius->SetValue(i, p.radius[k]);
    velocity->SetTuple3(i, p.vx[k], p.vy[k], p.vz[k]);
    omega->SetTuple3(i, p.wx[k], p.wy[k], p.wz[k]);
    force->SetTuple3(i, p.fx[k], p.fy[k], p.fz[k]);
    coordination->SetValue(i, z[k]);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetVerts(verts);
  vtkDataArray* arrays[] = {radius.Get(), velocity.Get(), omega.Get(), force.Get(),
                            coordination.Get()};
  for (vtkDataArray* a : arrays) data->GetPointData()->AddArray(a);
  write_polydata(file, data);
}

void write_geometry_vtp(const std::filesystem::path& file, const Simulation& sim,
                        double height_m) {
  constexpr int segments = 64;  // polygon resolution of the circles
  const double rc = sim.side.radius_m;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIntArray> part;
  part->SetName("part");
  auto ring = [&](double z) {
    const vtkIdType first = points->GetNumberOfPoints();
    for (int k = 0; k < segments; ++k) {
      const double a = 2 * std::numbers::pi * k / segments;
      points->InsertNextPoint(rc * std::cos(a), rc * std::sin(a), z);
    }
    return first;
  };
  auto disk = [&](double z, int part_id) {
    const vtkIdType first = ring(z);
    polys->InsertNextCell(segments);
    for (int k = 0; k < segments; ++k) polys->InsertCellPoint(first + k);
    part->InsertNextValue(part_id);
  };
  disk(sim.base.z_m, 0);
  const vtkIdType bottom = ring(sim.base.z_m), top = ring(sim.base.z_m + height_m);
  for (int k = 0; k < segments; ++k) {
    const vtkIdType next = (k + 1) % segments;
    const vtkIdType quad[4] = {bottom + k, bottom + next, top + next, top + k};
    polys->InsertNextCell(4, quad);
    part->InsertNextValue(1);
  }
  if (sim.piston.active) disk(sim.piston.z_m, 2);
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetPolys(polys);
  data->GetCellData()->AddArray(part);
  write_polydata(file, data);
}

void write_polygons_vtp(const std::filesystem::path& file, const std::vector<Polygon3>& polygons) {
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> polys;
  vtkNew<vtkIntArray> part;
  part->SetName("part");
  for (const Polygon3& polygon : polygons) {
    polys->InsertNextCell(static_cast<int>(polygon.corners.size()));
    for (const Vec3& c : polygon.corners) polys->InsertCellPoint(points->InsertNextPoint(c.x, c.y, c.z));
    part->InsertNextValue(polygon.part);
  }
  vtkNew<vtkPolyData> data;
  data->SetPoints(points);
  data->SetPolys(polys);
  data->GetCellData()->AddArray(part);
  write_polydata(file, data);
}

void write_flow_field_vti(const std::filesystem::path& file, const FlowField& field, double depth_m,
                          double dead_speed_m_s) {
  std::filesystem::create_directories(file.parent_path());
  vtkNew<vtkImageData> image;
  image->SetDimensions(static_cast<int>(field.nx) + 1, 2, static_cast<int>(field.nz) + 1);
  image->SetSpacing(field.bin_x_m, depth_m, field.bin_z_m);
  image->SetOrigin(0, 0, 0);
  const auto cells = static_cast<vtkIdType>(field.nx * field.nz);
  auto velocity = vector_array("velocity_m_s", cells);
  auto scalar = [&](const char* name) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(cells);
    return a;
  };
  auto speed = scalar("speed_m_s");
  auto solid = scalar("solid_fraction");
  auto grain_speed = scalar("mean_grain_speed_m_s");
  vtkNew<vtkIntArray> dead;
  dead->SetName("dead_zone");
  dead->SetNumberOfTuples(cells);
  // VTK numbers the cells x fastest, then y (one layer), then z: the field's own order.
  for (vtkIdType c = 0; c < cells; ++c) {
    const auto b = static_cast<std::size_t>(c);
    const double vx = field.velocity_x_m_s[b], vz = field.velocity_z_m_s[b];
    velocity->SetTuple3(c, vx, 0, vz);
    speed->SetValue(c, std::hypot(vx, vz));
    solid->SetValue(c, field.solid_fraction[b]);
    grain_speed->SetValue(c, field.mean_grain_speed_m_s[b]);
    dead->SetValue(c, field.solid_fraction[b] > 0 && field.mean_grain_speed_m_s[b] < dead_speed_m_s ? 1 : 0);
  }
  vtkDataArray* arrays[] = {velocity.Get(), speed.Get(), solid.Get(), grain_speed.Get(), dead.Get()};
  for (vtkDataArray* a : arrays) image->GetCellData()->AddArray(a);
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetFileName(file.string().c_str());
  writer->SetInputData(image);
  writer->SetDataModeToBinary();
  if (writer->Write() != 1) throw std::runtime_error("cannot write " + file.string());
}

void PvdSeries::write(const std::filesystem::path& pvd_file) const {
  std::ofstream out(pvd_file);
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
         "  <Collection>\n";
  for (const Entry& e : entries_)
    out << fmt::format("    <DataSet timestep=\"{:.9g}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                       e.time_s, e.file);
  out << "  </Collection>\n</VTKFile>\n";
  if (!out) throw std::runtime_error("cannot write " + pvd_file.string());
}

}  // namespace graincal::native
