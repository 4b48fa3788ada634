#include "mpbench/core/number_list.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>

namespace mpb {

std::optional<std::vector<double>> parse_number_list(const std::string& text) {
  std::vector<double> out;
  size_t pos = 0;
  for (;;) {
    const size_t comma = text.find(',', pos);
    const std::string part =
        text.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || errno != 0 || !std::isfinite(v)) return std::nullopt;
    out.push_back(v);
    if (comma == std::string::npos) return out;
    pos = comma + 1;
  }
}

}  // namespace mpb
