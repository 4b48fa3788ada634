// mpbench summarize results.jsonl [more.jsonl ...] [--json]
// The records go into a private in-memory database and are summarised by the same SQL as the
// server's summary endpoint (db/summary.hpp), so both report the same numbers.
#include <iostream>

#include "cli/command.hpp"
#include "mpbench/db/summary.hpp"
#include "mpbench/experiment/jsonl.hpp"
#include "mpbench/experiment/summary.hpp"

MPB_COMMAND(summarize, "the paper's Tables I and II from result files (--json)") {
  std::vector<mpb::TrialRecord> records;
  while (auto path = args.positional()) {
    auto read = mpb::read_records(*path);
    if (!read) {
      std::cerr << "mpbench summarize: " << read.error().message << "\n";
      return 1;
    }
    records.insert(records.end(), std::make_move_iterator(read->begin()),
                   std::make_move_iterator(read->end()));
  }
  const bool as_json = args.flag("json");
  args.finish();
  if (records.empty()) {
    std::cerr << "mpbench summarize: no result lines (give one or more results.jsonl files)\n";
    return 1;
  }
  const nlohmann::json summary = mpb::db::summarize_records(records);
  if (as_json)
    std::cout << summary.dump(2) << "\n";
  else
    std::cout << mpb::format_summary_text(summary);
  return 0;
}
