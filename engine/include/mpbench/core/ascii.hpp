#pragma once
// ASCII case folding for format names and file extensions: locale-independent, and defined for
// every byte (std::tolower on a negative char is undefined).
#include <cctype>
#include <string>

namespace mpb {

inline std::string ascii_lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace mpb
