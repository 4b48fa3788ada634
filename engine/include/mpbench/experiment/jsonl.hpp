#pragma once
// Result files: one JSON object per line (the runner's output, shards, imports).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"

namespace mpb {

// Every non-empty line must be a JSON object; the error names the file and line number.
Result<std::vector<nlohmann::json>> read_jsonl(const std::string& path);

}  // namespace mpb
