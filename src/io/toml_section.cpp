#include "io/toml_section.hpp"

namespace graincal {

toml::table parse_toml_file(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw ConfigError(fmt::format("{}: file not found", path.string()));
  try {
    return toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw ConfigError(fmt::format("{}:{}: {}", path.string(), e.source().begin.line, e.description()));
  }
}

}  // namespace graincal
