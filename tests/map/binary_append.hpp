#pragma once
// Test inputs written byte by byte: a value's bytes appended in little- or big-endian order, for
// the binary PCD, PLY and hostile-input tests.
#include <algorithm>
#include <bit>
#include <cstring>
#include <string>

namespace mpb::test {

template <typename T>
void append_binary(std::string& s, T v, bool big_endian = false) {
  char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(raw, raw + sizeof(T));
  s.append(raw, sizeof(T));
}

}  // namespace mpb::test
