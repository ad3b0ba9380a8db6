// libFuzzer target: the Instron Bluehill reader, the lab-header reader and the blank-test fit
// on arbitrary file contents. Anything but a ConfigError (the readers' one way to refuse a
// file) is a bug: an uncaught exception aborts, and the sanitizers catch memory errors.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "core/frame_compliance.hpp"
#include "io/instron.hpp"
#include "io/lab_header.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("graincal_fuzz_instron_" + std::to_string(getpid()) + ".csv");
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const graincal::InstronData parsed = graincal::read_instron_csv(path);
    try {
      graincal::read_lab_header(parsed);
    } catch (const graincal::ConfigError&) {
    }
    try {
      graincal::fit_blank_test(parsed.curve, path.string());
    } catch (const graincal::ConfigError&) {
    }
  } catch (const graincal::ConfigError&) {
  }
  return 0;
}
