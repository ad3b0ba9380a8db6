// Effects are modules: each registered effect lives in src/diagnosis/effects/<name>.cpp and
// one line of effects/list.hpp, and nothing else in the library or the CLI names it or its
// parameters (the diagnosis and the engine model loop over the registry).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/text_file.hpp"
#include "diagnosis/effects/registry.hpp"

using namespace graincal;
using namespace graincal::diagnosis;
namespace fs = std::filesystem;

namespace {

const fs::path kSource = GRAINCAL_SOURCE_DIR;
const fs::path kEffects = kSource / "src" / "diagnosis" / "effects";

// Every source file of the library, the CLI and the benchmarks.
std::vector<fs::path> code_files() {
  std::vector<fs::path> out;
  for (const char* dir : {"src", "calib", "bench"})
    for (const auto& entry : fs::recursive_directory_iterator(kSource / dir))
      if (entry.is_regular_file()) out.push_back(entry.path());
  return out;
}

// "file:line" of every line of `files` (but `allowed`) that matches `pattern`.
std::vector<std::string> occurrences(const std::vector<fs::path>& files, const std::regex& pattern,
                                     const std::vector<fs::path>& allowed) {
  std::vector<std::string> out;
  for (const auto& file : files) {
    if (std::find(allowed.begin(), allowed.end(), file) != allowed.end()) continue;
    std::istringstream text(read_text_file(file));
    int number = 0;
    for (std::string line; std::getline(text, line);) {
      ++number;
      if (std::regex_search(line, pattern))
        out.push_back(fs::relative(file, kSource).string() + ":" + std::to_string(number) + ": " + line);
    }
  }
  return out;
}

std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += "\n  " + l;
  return out;
}

}  // namespace

TEST(EffectModules, NoEffectNameAppearsOutsideItsOwnFileAndTheRegistry) {
  const auto files = code_files();
  ASSERT_GT(files.size(), 50u);
  for (const Effect& effect : effect_registry()) {
    const fs::path own = kEffects / (effect.name + ".cpp");
    ASSERT_TRUE(fs::exists(own)) << effect.name << " has no file of its own";
    const std::vector<fs::path> allowed{own, kEffects / "list.hpp"};
    const auto names = occurrences(files, std::regex("\\b" + effect.name + "\\b"), allowed);
    EXPECT_TRUE(names.empty()) << "effect '" << effect.name << "' is named outside its file:" << joined(names);
    for (const auto& p : effect.parameters) {
      const auto params = occurrences(files, std::regex("\"" + p.name + "\""), allowed);
      EXPECT_TRUE(params.empty()) << "parameter '" << p.name << "' of " << effect.name
                                  << " is named outside its file:" << joined(params);
    }
  }
}

TEST(EffectModules, EachEffectIsOneLineOfTheList) {
  const std::string list = read_text_file(kEffects / "list.hpp");
  std::size_t lines = 0;
  for (const Effect& effect : effect_registry()) {
    const std::regex entry("^\\s*X\\(" + effect.name + "\\)");
    std::istringstream text(list);
    std::size_t found = 0;
    for (std::string line; std::getline(text, line);) found += std::regex_search(line, entry) ? 1 : 0;
    EXPECT_EQ(found, 1u) << effect.name;
    lines += found;
  }
  // Nothing is listed that the registry does not build (and no effect is built twice).
  std::size_t entries = 0;
  std::istringstream text(list);
  for (std::string line; std::getline(text, line);) entries += std::regex_search(line, std::regex("^\\s*X\\(")) ? 1 : 0;
  EXPECT_EQ(entries, lines);
  EXPECT_EQ(lines, effect_registry().size());
}
