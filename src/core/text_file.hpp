#pragma once
// Whole-file reads for logs, dumps and reports: empty text when the file is missing or
// unreadable (a run that never wrote its log is classified by its callers).
#include <filesystem>
#include <string>

namespace graincal {

std::string read_text_file(const std::filesystem::path& path);

}  // namespace graincal
