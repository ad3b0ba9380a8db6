#pragma once
// ParaView's index of the frames a LIGGGHTS deck wrote (vtk/particles_<step>.vtp).
#include <filesystem>

namespace graincal {

// vtk_dir/particles.pvd over vtk_dir/particles_<step>.vtp in step order, each at step x
// timestep_s; nothing when vtk_dir does not exist.
void write_liggghts_pvd(const std::filesystem::path& vtk_dir, double timestep_s);

}  // namespace graincal
