// mpbench import: load runner or shard output (JSONL) into a results database, idempotently.
#include <filesystem>
#include <iostream>

#include "cli/command.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/import.hpp"
#include "mpbench/experiment/jsonl.hpp"

namespace {
struct BadLine {
  std::string message;
};
}  // namespace

MPB_COMMAND(import, "load results.jsonl into a database: FILE... --db DB [--name EXPERIMENT]") {
  std::vector<std::string> files;
  while (auto f = args.positional()) files.push_back(*f);
  const std::string db_path = args.required("db");
  const auto name = args.option("name");
  args.finish();
  if (files.empty()) throw mpb::cli::UsageError("missing results file(s) to import");
  mpb::db::Database db(db_path);
  for (const auto& file : files) {
    auto lines = mpb::read_jsonl(file);
    if (!lines) {
      std::cerr << "mpbench import: " << lines.error().message << "\n";
      return 1;
    }
    const std::string fallback = name ? *name : std::filesystem::path(file).stem().string();
    // One transaction per file: a file is imported whole or not at all.
    mpb::db::ImportCounts n;
    try {
      n = db.write([&](mpb::db::Connection& c) {
        auto counts = mpb::db::import_lines(c, *lines, fallback);
        if (!counts) throw BadLine{counts.error().message};  // rolls the file back
        return *counts;
      });
    } catch (const BadLine& bad) {
      std::cerr << "mpbench import: " << file << ": " << bad.message << " (nothing imported)\n";
      return 1;
    }
    std::cout << file << ": " << n.lines << " lines, " << n.added << " trials added, "
              << n.duplicates << " already present, " << n.experiments_created
              << " experiments and " << n.maps_created << " maps created\n";
  }
  return 0;
}
