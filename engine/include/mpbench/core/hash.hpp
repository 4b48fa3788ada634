#pragma once
// FNV-1a, 64 bits: the content ids of maps and scans ("same bytes, same id" across runs and
// machines). Not cryptographic. Pass a previous hash as `h` to hash several parts in sequence.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace mpb {

inline constexpr uint64_t kFnv1aBasis = 1469598103934665603ull;

inline uint64_t fnv1a64(std::string_view bytes, uint64_t h = kFnv1aBasis) {
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  return h;
}

// 16 lower-case hex digits.
inline std::string hex16(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace mpb
