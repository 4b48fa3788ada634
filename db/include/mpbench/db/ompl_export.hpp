#pragma once
// Export of an experiment in OMPL's benchmark database schema (the tables
// ompl_benchmark_statistics.py creates: experiments, plannerConfigs, enums, runs, progress), so
// Planner Arena (plannerarena.org) and OMPL's scripts read it. Mapping:
//  - one OMPL experiment per map kind of our experiment ("smoke: maze"), so Planner Arena's
//    problem selector compares planners per environment type as the paper's tables do;
//  - one planner config per (front-end, back-end) pair, named "jps+gcopter", settings = the
//    pair's parameters from the spec;
//  - one run per trial; time = front-end + corridor + back-end seconds, solved = total success,
//    and every other metric as its own column (BOOLEAN/REAL/INTEGER, as OMPL declares them).
#include <cstdint>
#include <string>

#include "mpbench/db/sqlite.hpp"

namespace mpb::db {

struct OmplExportCounts {
  int64_t experiments = 0, planner_configs = 0, runs = 0;
};

// Writes a new SQLite file at `out_path` (which must not exist). The file is left in rollback
// journal mode, so it is one self-contained file to download.
OmplExportCounts export_ompl(Connection& src, int64_t experiment_id, const std::string& out_path);

}  // namespace mpb::db
