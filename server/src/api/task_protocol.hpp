#pragma once
// What the job queue and its task worker processes say to each other over a pipe pair
// (docs/server.md, "Task workers"): frames of a 4-byte little-endian length and a MessagePack
// body (nlohmann::json::to_msgpack), so doubles and the binary map survive exactly.
//
//   queue -> worker  {"experiment", "map_index", "problem_index", "frontend_index",
//                     "cpu_limit_s", ["spec"] (first task of an experiment on this worker),
//                     ["map_error"] (the map killed its workers: use an unavailable map)}
//   worker -> queue  {"phase": "map"} before preparing a map, {"phase": "task"} before running
//                    the trial (every task, its map prepared or cached); then
//                    {"ok": true, "map_uid", "map": MapReport|null, "results": [{"line" (the
//                     record as JSON),
//                     "artifacts"}]} or {"ok": false, "error": "..."}
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/experiment/map_instance.hpp"

namespace mpb::server {

// The largest frame either side accepts (a task's trajectories are a few MB at most).
constexpr uint32_t kMaxFrameBytes = 512u << 20;

// Blocking write of one frame; false when the pipe is closed.
bool write_frame(int fd, const nlohmann::json& message);

enum class FrameStatus { ok, closed, timeout, invalid };
// Reads one frame, waiting until `deadline` at most (time_point::max(): no deadline).
FrameStatus read_frame(int fd, std::chrono::steady_clock::time_point deadline,
                       nlohmann::json& message);

// What the queue stores of a map a worker prepared: the maps row (uid, record, grid, encoded
// voxels, ECS) and the map's problems. Only maps that could be made are reported.
nlohmann::json map_report(const MapInstance& map);
struct StoredMapReport {
  db::MapRow row;
  std::vector<db::ProblemRow> problems;  // map_id filled in by the caller
};
StoredMapReport parse_map_report(const nlohmann::json& report);

}  // namespace mpb::server
