#pragma once
// The transport every external planner shares, front-end or back-end (docs/planners.md): one
// long-lived process per planner and worker thread, the hello once per process, the map once per
// map, then one request and one answer line per problem under a deadline. What can go wrong in
// the transport is one of three failures mpbench decides (crash, timeout, protocol_error); the
// process is then stopped, so the next problem starts a new one.
#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "mpbench/core/child_process.hpp"
#include "mpbench/frontend/external.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb::external {

struct Failure {
  enum class Kind { crash, timeout, protocol_error };
  Kind kind = Kind::crash;
  std::string reason;
};

// One answer line, or the failure that took its place.
struct Exchange {
  std::optional<Failure> failure;
  std::string line;
  // Wall time from writing the request to reading the answer (or giving up on it); nothing when
  // the request could not be written.
  std::optional<double> roundtrip_ms;
};

class Session {
 public:
  // Starts the process when none runs (hello within startup_ms), then sends `map` unless the
  // process holds it already (map_ok within startup_ms).
  std::optional<Failure> prepare(const ExternalPlanner& planner, const VoxelMap& map);
  const std::string& map_id() const { return map_id_; }
  int64_t next_id() { return next_id_++; }
  // Writes `request` and reads one answer line within `limit_ms`.
  Exchange exchange(const std::string& request, double limit_ms);
  // Stops the process (after an answer that broke the protocol): the next problem starts afresh.
  void drop();

 private:
  Failure broken(Failure::Kind kind, std::string reason);
  Failure died(const std::string& when);
  std::optional<Failure> read(std::string& line, double timeout_ms, const std::string& when);

  ChildProcess process_;
  std::string map_id_;  // the map the process holds
  int64_t next_id_ = 1;
};

// The session of planner `name` for the calling thread (kept until the thread ends).
Session& session_of(const std::string& name);

// The answer line as a JSON object of type "result" answering request `id`; the reason when it
// is not one.
std::optional<nlohmann::json> parse_answer(const std::string& line, int64_t id, std::string& why);

nlohmann::json point_json(const Eigen::Vector3d& p);
// A finite [x, y, z].
std::optional<Eigen::Vector3d> point_from_json(const nlohmann::json& j);

// "crash", "timeout", "protocol_error".
const char* to_string(Failure::Kind kind);

}  // namespace mpb::external
