// mpbench merge shard1.jsonl shard2.jsonl ... --out all.jsonl
// Joins shard outputs into one file in task order; a trial present twice is kept once.
#include <algorithm>
#include <fstream>
#include <iostream>
#include <set>

#include "cli/command.hpp"
#include "mpbench/experiment/jsonl.hpp"

MPB_COMMAND(merge, "join shard result files in task order (--out FILE)") {
  std::vector<std::string> inputs;
  while (auto path = args.positional()) inputs.push_back(*path);
  const std::string out_path = args.required("out");
  args.finish();
  if (inputs.empty()) throw mpb::cli::UsageError("give the shard files to merge");

  std::vector<nlohmann::json> lines;
  for (const auto& path : inputs) {
    auto read = mpb::read_jsonl(path);
    if (!read) {
      std::cerr << "mpbench merge: " << read.error().message << "\n";
      return 1;
    }
    lines.insert(lines.end(), read->begin(), read->end());
  }
  auto key = [](const nlohmann::json& l) {
    return std::make_tuple(l.value("experiment", std::string()), l.value("task_index", 0),
                           l.value("backend_index", 0));
  };
  std::stable_sort(lines.begin(), lines.end(),
                   [&](const auto& a, const auto& b) { return key(a) < key(b); });
  std::ofstream out(out_path, std::ios::trunc);
  if (!out) {
    std::cerr << "mpbench merge: cannot write '" << out_path << "'\n";
    return 1;
  }
  std::set<decltype(key(lines.front()))> seen;
  size_t written = 0;
  for (const auto& l : lines)
    if (seen.insert(key(l)).second) {
      out << l.dump() << '\n';
      ++written;
    }
  std::cerr << "merged " << written << " trials from " << inputs.size() << " files into "
            << out_path << "\n";
  return out ? 0 : 1;
}
