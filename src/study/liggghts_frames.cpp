#include "study/liggghts_frames.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "native/vtk_output.hpp"

namespace graincal {

namespace fs = std::filesystem;

void write_liggghts_pvd(const fs::path& vtk_dir, double timestep_s) {
  std::vector<std::pair<long, std::string>> frames;
  if (!fs::is_directory(vtk_dir)) return;
  for (const auto& entry : fs::directory_iterator(vtk_dir)) {
    const std::string name = entry.path().filename().string();
    long step = 0;
    if (name.rfind("particles_", 0) == 0 && entry.path().extension() == ".vtp" &&
        std::sscanf(name.c_str(), "particles_%ld.vtp", &step) == 1)
      frames.push_back({step, name});
  }
  std::sort(frames.begin(), frames.end());
  native::PvdSeries pvd;
  for (const auto& [step, name] : frames) pvd.add(static_cast<double>(step) * timestep_s, name);
  pvd.write(vtk_dir / "particles.pvd");
}

}  // namespace graincal
