#pragma once
// Result files: one JSON object per line (the runner's output, shards, imports), read back into
// trial records.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"
#include "mpbench/experiment/trial_record.hpp"

namespace mpb {

// A result line as read back: the record and, when the line carries them, its artifacts: key
// "artifacts" as artifacts_to_json writes them, or key "artifacts_deflated" as `mpbench run
// --artifacts` writes them (db/compress.hpp unpacks it). null when absent.
struct TrialLine {
  TrialRecord record;
  nlohmann::json artifacts;
  nlohmann::json artifacts_deflated;
};

// Parses result lines into records (simdjson: a million-line import is not parse-bound). Missing
// keys keep their defaults (lines written before a field existed); a key of the wrong type is an
// error naming it; unknown keys are ignored. Keeps its buffers and the parameter objects it has
// seen (most lines repeat them), so use one reader per file and thread.
class TrialLineReader {
 public:
  TrialLineReader();
  ~TrialLineReader();
  TrialLineReader(const TrialLineReader&) = delete;
  TrialLineReader& operator=(const TrialLineReader&) = delete;
  Result<TrialLine> parse(std::string_view line);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One line given as JSON (tests, API bodies): the same decoding as TrialLineReader.
Result<TrialRecord> trial_record_from_json(const nlohmann::json& line);

// Every non-empty line must be a JSON object; the error names the file and line number.
Result<std::vector<nlohmann::json>> read_jsonl(const std::string& path);

// Streams a result file, one line in memory at a time. Stops at the first line that is not a
// trial record (the error names file and line) or at the first error `each` returns.
using LineVisitor = std::function<Status(TrialLine&& line)>;
Status for_each_trial_line(const std::string& path, const LineVisitor& each);

// Every record of the file.
Result<std::vector<TrialRecord>> read_records(const std::string& path);

}  // namespace mpb
