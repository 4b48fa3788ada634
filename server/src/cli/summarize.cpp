// mpbench summarize results.jsonl [more.jsonl ...] [--json]
#include <iostream>

#include "cli/command.hpp"
#include "mpbench/experiment/jsonl.hpp"
#include "mpbench/experiment/summary.hpp"

MPB_COMMAND(summarize, "the paper's Tables I and II from result files (--json)") {
  std::vector<nlohmann::json> lines;
  while (auto path = args.positional()) {
    auto read = mpb::read_jsonl(*path);
    if (!read) {
      std::cerr << "mpbench summarize: " << read.error().message << "\n";
      return 1;
    }
    lines.insert(lines.end(), read->begin(), read->end());
  }
  const bool as_json = args.flag("json");
  args.finish();
  if (lines.empty()) {
    std::cerr << "mpbench summarize: no result lines (give one or more results.jsonl files)\n";
    return 1;
  }
  const nlohmann::json summary = mpb::summarize_lines(lines);
  if (as_json)
    std::cout << summary.dump(2) << "\n";
  else
    std::cout << mpb::format_summary_text(summary);
  return 0;
}
