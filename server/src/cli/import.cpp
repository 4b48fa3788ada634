// mpbench import: load runner or shard output (JSONL) into a results database, idempotently.
// Files are streamed: one line in memory at a time, one transaction per file (a file is
// imported whole or not at all).
#include <filesystem>
#include <iostream>

#include "cli/command.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/import.hpp"
#include "mpbench/experiment/jsonl.hpp"

namespace {
struct BadFile {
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
  for (const auto& file : files)
    if (!std::filesystem::is_regular_file(file)) {
      std::cerr << "mpbench import: cannot open '" << file << "'\n";
      return 1;
    }
  mpb::db::Database db(db_path);
  for (const auto& file : files) {
    const std::string fallback = name ? *name : std::filesystem::path(file).stem().string();
    mpb::db::ImportCounts n;
    try {
      n = db.write([&](mpb::db::Connection& c) {
        // One transaction per file: a large page cache keeps SQLite from spilling it early.
        c.exec("PRAGMA cache_size=-262144");
        // A result line is 2-3 kB: a file of more lines than the database holds trials is
        // loaded with the indexes built once at the end.
        const auto lines = static_cast<int64_t>(std::filesystem::file_size(file) / 2048);
        mpb::db::ResultImporter importer(c, fallback, mpb::db::worth_bulk_loading(c, lines));
        auto read = mpb::for_each_trial_line(file, [&](mpb::TrialLine&& line) -> mpb::Status {
          auto added = importer.add(line);
          if (!added) return added.error();
          return mpb::Ok{};
        });
        if (!read) throw BadFile{read.error().message};  // rolls the file back
        return importer.finish();
      });
    } catch (const BadFile& bad) {
      std::cerr << "mpbench import: " << bad.message << " (nothing of it imported)\n";
      return 1;
    }
    std::cout << file << ": " << n.lines << " lines, " << n.added << " trials added ("
              << n.artifacts << " with artifacts), " << n.duplicates << " already present, "
              << n.experiments_created << " experiments and " << n.maps_created
              << " maps created\n";
  }
  return 0;
}
