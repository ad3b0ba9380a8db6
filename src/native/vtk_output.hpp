#pragma once
// ParaView output of the native kernel: particles per frame (.vtp) with a .pvd series, the
// oedometer geometry (base, side cylinder, piston) and other walls as polygons (.vtp), binned
// flow fields (.vti).
#include <filesystem>
#include <string>
#include <vector>

#include "core/dryer.hpp"
#include "native/simulation.hpp"

namespace graincal::native {

// Points at the particle centres, one vertex cell each; point data: radius_m, velocity_m_s,
// angular_velocity_rad_s, force_n, coordination (touching particles and walls).
void write_particles_vtp(const std::filesystem::path& file, const Simulation& sim);

// Base disk (part 0), side cylinder (part 1) up to height_m, piston disk (part 2, when
// active); cell data "part".
void write_geometry_vtp(const std::filesystem::path& file, const Simulation& sim,
                        double height_m);

// Flat polygons (each a list of corners), cell data "part" = the polygon's part id: the dryer
// channel's walls and baffles.
struct Polygon3 {
  std::vector<Vec3> corners;
  int part = 0;
};
void write_polygons_vtp(const std::filesystem::path& file, const std::vector<Polygon3>& polygons);

// A field on bins of the plane x-z, one cell per bin, the slab's depth thick (.vti image
// data): cell arrays velocity_m_s (x, 0, z), speed_m_s, solid_fraction, mean_grain_speed_m_s
// and dead_zone (1 where the grains' mean speed is below dead_speed_m_s).
void write_flow_field_vti(const std::filesystem::path& file, const FlowField& field, double depth_m,
                          double dead_speed_m_s);

// A ParaView collection: one (time, file) entry per frame; files relative to the .pvd.
class PvdSeries {
 public:
  void add(double time_s, const std::string& relative_file) { entries_.push_back({time_s, relative_file}); }
  void write(const std::filesystem::path& pvd_file) const;

 private:
  struct Entry {
    double time_s;
    std::string file;
  };
  std::vector<Entry> entries_;
};

}  // namespace graincal::native
