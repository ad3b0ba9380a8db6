#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "core/error.hpp"
#include "native/oedometer.hpp"

namespace graincal::native {

std::vector<Sphere> read_liggghts_dump(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(fmt::format("{}: cannot open", file.string()));
  std::vector<Sphere> spheres;
  std::string line;
  std::size_t line_no = 0;
  std::size_t expected = 0;
  int cx = -1, cy = -1, cz = -1, cr = -1, cmol = -1;
  std::size_t ncols = 0;
  bool in_atoms = false, next_is_count = false;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.rfind("ITEM:", 0) == 0) {
      in_atoms = false;
      next_is_count = line.find("NUMBER OF ATOMS") != std::string::npos;
      if (line.rfind("ITEM: ATOMS", 0) == 0) {
        // A new snapshot: keep only the last one in the file.
        spheres.clear();
        std::istringstream cols(line.substr(11));
        std::string name;
        ncols = 0;
        cx = cy = cz = cr = cmol = -1;
        for (int k = 0; cols >> name; ++k, ++ncols) {
          if (name == "x") cx = k;
          if (name == "y") cy = k;
          if (name == "z") cz = k;
          if (name == "radius") cr = k;
          if (name == "mol") cmol = k;
        }
        if (cx < 0 || cy < 0 || cz < 0 || cr < 0)
          throw ConfigError(fmt::format("{}:{}: ITEM: ATOMS needs columns x y z radius",
                                        file.string(), line_no));
        in_atoms = true;
      }
      continue;
    }
    if (next_is_count) {
      expected = std::stoul(line);
      next_is_count = false;
      continue;
    }
    if (!in_atoms || line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream row(line);
    std::vector<double> v(ncols);
    for (double& value : v)
      if (!(row >> value))
        throw ConfigError(fmt::format("{}:{}: expected {} numbers", file.string(), line_no, ncols));
    spheres.push_back({v[static_cast<std::size_t>(cx)], v[static_cast<std::size_t>(cy)],
                       v[static_cast<std::size_t>(cz)], v[static_cast<std::size_t>(cr)],
                       cmol >= 0 ? static_cast<long>(v[static_cast<std::size_t>(cmol)]) : 0L});
  }
  if (spheres.empty()) throw ConfigError(fmt::format("{}: no atoms found", file.string()));
  if (expected && spheres.size() != expected)
    throw ConfigError(fmt::format("{}: NUMBER OF ATOMS says {}, read {}", file.string(),
                                  expected, spheres.size()));
  return spheres;
}

}  // namespace graincal::native
