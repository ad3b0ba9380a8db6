#pragma once
// Whether a run folder can take a run's files. A full or read-only disk is no run's fault: a
// job stops with RunFolderError and a message instead of scoring the run as failed (a restart
// after the disk is fixed goes on from the cache).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace graincal {

class RunFolderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Below this a run's files (a CI-scale compression writes about 1 MiB) may be cut short.
inline constexpr std::uintmax_t kMinimumFreeBytes = std::uintmax_t{1} << 20;

// Why files cannot be written under `dir` now (nullopt: they can): its file system is mounted
// read-only or has less than kMinimumFreeBytes left. `dir` need not exist yet (its nearest
// existing parent is asked).
std::optional<std::string> run_folder_problem(const std::filesystem::path& dir);

// The message a job stops with when `dir` cannot take files for `why`.
std::string run_folder_stop_message(const std::filesystem::path& dir, const std::string& why);

// `text` into `path` through a temporary file and a rename, so that a reader never sees half a
// file; throws RunFolderError naming the path and the system's reason when it cannot.
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

// `line` and a newline appended to `path` (opened and closed each time, so that nothing of the
// job holds the folder open between writes); throws RunFolderError as above.
void append_line(const std::filesystem::path& path, const std::string& line);

}  // namespace graincal
