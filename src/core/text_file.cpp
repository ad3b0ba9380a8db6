#include "core/text_file.hpp"

#include <fstream>
#include <sstream>

namespace graincal {

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

}  // namespace graincal
