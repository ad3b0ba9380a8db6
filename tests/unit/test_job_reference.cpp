// docs/job-reference.md documents every field the TOML readers accept: for each section the
// readers check (config_sections(), the very lists that reject unknown fields) the document
// has a "## <heading>" part with a table row "| `field` | ..." for every field, and it
// documents no section or field the readers lack.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "io/config.hpp"

using namespace graincal;

namespace {

const std::filesystem::path kReference = std::filesystem::path(GRAINCAL_SOURCE_DIR) / "docs" / "job-reference.md";

struct Part {
  std::vector<std::string> lines;
};

// The document split at its "## " headings (not "### "); text above the first one is dropped.
std::map<std::string, Part> parts_of(const std::filesystem::path& path, std::vector<std::string>* order) {
  std::ifstream in(path);
  std::map<std::string, Part> parts;
  std::string line;
  Part* current = nullptr;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.rfind("## ", 0) == 0) {
      std::string heading = line.substr(3);
      while (!heading.empty() && heading.back() == ' ') heading.pop_back();
      order->push_back(heading);
      current = &parts[heading];
    } else if (current) {
      current->lines.push_back(line);
    }
  }
  return parts;
}

// The field a table row documents, "| `field` | ..." -> "field"; empty for any other line.
std::string row_field(const std::string& line) {
  std::size_t k = 0;
  while (k < line.size() && line[k] == ' ') ++k;
  if (line.compare(k, 1, "|") != 0) return "";
  ++k;
  while (k < line.size() && line[k] == ' ') ++k;
  if (line.compare(k, 1, "`") != 0) return "";
  const std::size_t close = line.find('`', k + 1);
  if (close == std::string::npos) return "";
  std::size_t after = close + 1;
  while (after < line.size() && line[after] == ' ') ++after;
  if (line.compare(after, 1, "|") != 0) return "";
  return line.substr(k + 1, close - k - 1);
}

// The fields of a part's field tables: rows above its first "### " subsection.
std::set<std::string> documented_fields(const Part& part) {
  std::set<std::string> fields;
  for (const auto& line : part.lines) {
    if (line.rfind("### ", 0) == 0) break;
    const std::string field = row_field(line);
    if (!field.empty()) fields.insert(field);
  }
  return fields;
}

}  // namespace

TEST(JobReference, ConfigSectionsAreDistinctAndNonEmpty) {
  std::set<std::string> headings;
  for (const auto& section : config_sections()) {
    EXPECT_TRUE(headings.insert(section.heading).second) << "heading '" << section.heading << "' appears twice";
    EXPECT_FALSE(section.keys.empty()) << "section '" << section.heading << "' accepts no field";
    const std::set<std::string> keys(section.keys.begin(), section.keys.end());
    EXPECT_EQ(keys.size(), section.keys.size()) << "section '" << section.heading << "' lists a field twice";
  }
}

TEST(JobReference, DocumentsEveryFieldTheReadersAccept) {
  ASSERT_TRUE(std::filesystem::exists(kReference)) << kReference << " is missing";
  std::vector<std::string> order;
  const auto parts = parts_of(kReference, &order);
  for (const auto& section : config_sections()) {
    const auto part = parts.find(section.heading);
    if (part == parts.end()) {
      ADD_FAILURE() << "docs/job-reference.md has no '## " << section.heading << "' heading, but the config reader has "
                    << "that section";
      continue;
    }
    const std::set<std::string> documented = documented_fields(part->second);
    for (const auto& key : section.keys)
      EXPECT_TRUE(documented.count(key)) << "docs/job-reference.md: field `" << key << "` of section '"
                                         << section.heading << "' is accepted by the config reader but has no row "
                                         << "'| `" << key << "` | ...' under '## " << section.heading << "'";
  }
}

TEST(JobReference, DocumentsNoSectionOrFieldTheReadersLack) {
  ASSERT_TRUE(std::filesystem::exists(kReference)) << kReference << " is missing";
  std::vector<std::string> order;
  const auto parts = parts_of(kReference, &order);
  std::map<std::string, std::set<std::string>> accepted;
  for (const auto& section : config_sections())
    accepted[section.heading] = std::set<std::string>(section.keys.begin(), section.keys.end());
  std::set<std::string> seen;
  for (const auto& heading : order) {
    EXPECT_TRUE(seen.insert(heading).second) << "docs/job-reference.md has '## " << heading << "' twice";
    const auto section = accepted.find(heading);
    if (section == accepted.end()) {
      ADD_FAILURE() << "docs/job-reference.md names section '## " << heading << "', which the config reader lacks";
      continue;
    }
    for (const auto& field : documented_fields(parts.at(heading)))
      EXPECT_TRUE(section->second.count(field)) << "docs/job-reference.md documents field `" << field << "` under '## "
                                                << heading << "', which the config reader does not accept there";
  }
}
