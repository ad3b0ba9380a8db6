#include "core/hash.hpp"

#include <fmt/format.h>

namespace graincal {
std::uint64_t fnv1a64(std::string_view text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}
std::string hash_hex(std::string_view text) { return fmt::format("{:016x}", fnv1a64(text)); }
}  // namespace graincal
