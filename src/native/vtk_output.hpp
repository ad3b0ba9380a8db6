#pragma once
// ParaView output of the native kernel: particles per frame (.vtp) with a .pvd series, and the
// oedometer geometry (base, side cylinder, piston) as polygons (.vtp).
#include <filesystem>
#include <string>
#include <vector>

#include "native/simulation.hpp"

namespace graincal::native {

// Points at the particle centres, one vertex cell each; point data: radius_m, velocity_m_s,
// angular_velocity_rad_s, force_n, coordination (touching particles and walls).
void write_particles_vtp(const std::filesystem::path& file, const Simulation& sim);

// Base disk (part 0), side cylinder (part 1) up to height_m, piston disk (part 2, when
// active); cell data "part".
void write_geometry_vtp(const std::filesystem::path& file, const Simulation& sim,
                        double height_m);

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
