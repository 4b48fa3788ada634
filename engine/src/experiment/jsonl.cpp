#include "mpbench/experiment/jsonl.hpp"

#include <fstream>

namespace mpb {

Result<std::vector<nlohmann::json>> read_jsonl(const std::string& path) {
  std::ifstream in(path);
  if (!in) return Error{"io", "cannot open '" + path + "'"};
  std::vector<nlohmann::json> lines;
  std::string text;
  for (size_t number = 1; std::getline(in, text); ++number) {
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded() || !j.is_object())
      return Error{"parse", path + ":" + std::to_string(number) + ": not a JSON object"};
    lines.push_back(std::move(j));
  }
  return lines;
}

}  // namespace mpb
