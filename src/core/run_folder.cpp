#include "core/run_folder.hpp"

#include <fcntl.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <fmt/format.h>

namespace graincal {
namespace fs = std::filesystem;

std::optional<std::string> run_folder_problem(const fs::path& dir) {
  fs::path probe = fs::absolute(dir);
  std::error_code ec;
  while (!fs::exists(probe, ec) && probe.has_parent_path() && probe != probe.parent_path()) probe = probe.parent_path();
  struct statvfs stats {};
  if (statvfs(probe.c_str(), &stats) != 0) return std::nullopt;  // nothing known: let the write tell
  if (stats.f_flag & ST_RDONLY) return std::string("its file system is read-only");
  const std::uintmax_t free_bytes = static_cast<std::uintmax_t>(stats.f_bavail) * stats.f_frsize;
  if (free_bytes < kMinimumFreeBytes)
    return fmt::format("its file system is full ({:.2f} MiB free)", static_cast<double>(free_bytes) / 1048576.0);
  return std::nullopt;
}

std::string run_folder_stop_message(const fs::path& dir, const std::string& why) {
  return fmt::format(
      "stopped: the run folder {} cannot take more files: {}. Free space (or make it writable) and run the same "
      "command again: finished simulations are kept",
      dir.string(), why);
}

namespace {

// Says what is wrong with the folder when it knows (full, read-only), else the system's reason.
[[noreturn]] void refuse(const fs::path& path, int error) {
  const auto problem = run_folder_problem(path.parent_path());
  throw RunFolderError(run_folder_stop_message(
      path.parent_path(), problem ? *problem : fmt::format("writing {}: {}", path.string(), std::strerror(error))));
}

// All of `text` into the open `fd`, then closes it; false (errno set) when either fails.
bool write_all_and_close(int fd, const std::string& text) {
  for (std::size_t written = 0; written < text.size();) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n == 0 ? ENOSPC : errno;
      ::close(fd);
      errno = error;
      return false;
    }
    written += static_cast<std::size_t>(n);
  }
  return ::close(fd) == 0;
}

}  // namespace

void write_file_atomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) refuse(tmp, errno);
  if (!write_all_and_close(fd, text)) {
    const int error = errno;
    ::unlink(tmp.c_str());
    refuse(tmp, error);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int error = errno;
    ::unlink(tmp.c_str());
    refuse(path, error);
  }
}

void append_line(const fs::path& path, const std::string& line) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0 || !write_all_and_close(fd, line + "\n")) refuse(path, errno);
}

}  // namespace graincal
