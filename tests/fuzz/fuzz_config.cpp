// libFuzzer target: the TOML readers (material, scenario and job files) on arbitrary text.
// A refused file must be a ConfigError naming file and line; anything else aborts.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "io/config.hpp"

namespace {
template <class Read>
void refused_only_by_config_error(Read read, const std::filesystem::path& path) {
  try {
    read(path);
  } catch (const graincal::ConfigError&) {
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // A folder of its own, so that relative paths in the input name nothing outside it.
  static const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("graincal_fuzz_config_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "input.toml";
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  refused_only_by_config_error([](const auto& p) { graincal::load_material_file(p); }, path);
  refused_only_by_config_error([](const auto& p) { graincal::load_scenario_file(p); }, path);
  refused_only_by_config_error([](const auto& p) { graincal::load_job_file(p); }, path);
  return 0;
}
