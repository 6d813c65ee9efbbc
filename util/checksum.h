#pragma once
// FNV-1a 64-bit: the checksum of Kerb's binary state files (optimizer state, network weights).
// Not cryptographic; it catches truncation and bit rot.
#include <cstddef>
#include <cstdint>

namespace kerb::util {

inline constexpr std::uint64_t kFnvOffset = 1469598103934665603ull;

inline std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t h = kFnvOffset) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

}  // namespace kerb::util
