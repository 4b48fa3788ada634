#pragma once
// "x,y,z" style lists of finite numbers, as the CLI (--start, --crop, --ecs) and the API (?crop=)
// take them. Callers word the error for their own channel.
#include <optional>
#include <string>
#include <vector>

namespace mpb {

// The numbers, or nothing when a part is empty, not a number, out of range or not finite.
std::optional<std::vector<double>> parse_number_list(const std::string& text);

}  // namespace mpb
