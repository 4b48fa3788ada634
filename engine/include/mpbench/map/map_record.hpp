#pragma once
// Provenance of a map: enough to regenerate a generated map bit for bit, or to name the cloud a
// real map came from.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "mpbench/map/problem.hpp"

namespace mpb {

struct MapRecord {
  std::string kind;  // "maze", "obstacle", "real", or "" for hand-made
  nlohmann::json params = nlohmann::json::object();  // resolved generator parameters
  uint64_t seed = 0;
  std::optional<Problem> fixed_problem;  // maze maps fix their start and goal cells
};

}  // namespace mpb
