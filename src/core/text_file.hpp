#pragma once
// Whole-file reads and writes for logs, dumps and reports: empty text when the file is missing or
// unreadable (a run that never wrote its log is classified by its callers).
#include <filesystem>
#include <string>

namespace graincal {

std::string read_text_file(const std::filesystem::path& path);
// Writes `text` to `path` (replacing it); throws ConfigError when the file cannot be written.
void write_text_file(const std::filesystem::path& path, const std::string& text);
// `name` as a file stem or identifier: every character but letters, digits, '-' and '_' becomes '_'.
std::string file_safe_name(std::string name);

}  // namespace graincal
