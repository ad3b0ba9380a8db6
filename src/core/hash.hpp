#pragma once
#include <cstdint>
#include <string>
#include <string_view>

namespace graincal {
// FNV-1a 64-bit: stable across platforms and runs, good enough to name cache folders.
std::uint64_t fnv1a64(std::string_view text);
std::string hash_hex(std::string_view text);  // 16 hex digits
}  // namespace graincal
