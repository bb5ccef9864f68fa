#pragma once
// FNV-1a (64 bit) over raw bytes, chained through `seed`: fingerprints that tie a checkpoint to the
// run that wrote it (the LBM's domain and settings, a DEM scene and its overrides).
#include <cstddef>
#include <cstdint>
#include <string>

#include <fmt/format.h>

namespace shearperm {

inline std::uint64_t fnv1a(const void* data, std::size_t bytes, std::uint64_t seed = 0xcbf29ce484222325ULL) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < bytes; ++i) seed = (seed ^ p[i]) * 0x100000001b3ULL;
  return seed;
}

/// FNV-1a of a text as 16 hex digits: the fingerprints the campaign and the shear runs record.
inline std::string fnv1a_hex(const std::string& text) { return fmt::format("{:016x}", fnv1a(text.data(), text.size())); }

}  // namespace shearperm
