#pragma once
// The front-end stage (paper, section IV-B): a path from start to goal on the inflated planning
// map. One small interface, as OMPL's Planner: everything a planner needs arrives in the request.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/robot.hpp"
#include "mpbench/map/problem.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

enum class FrontEndStatus {
  solved,
  timeout,             // the budget ran out before any path reached the goal region
  no_path,             // the search space is exhausted: no path exists at this resolution
  expansion_limit,     // a search hit its documented expansion cap
  start_in_collision,  // start outside the map or in an (inflated) obstacle
  goal_in_collision,
  invalid_input,   // NaN, bad parameters
  crash,           // the planner threw (or an external planner's process died); see `reason`
  protocol_error,  // an external planner answered something that is not the protocol
  invalid_path,    // the returned path misses the start or goal region or crosses an obstacle
};
std::string_view to_string(FrontEndStatus status);

// Wall-clock by default, as in the paper (0.2 s). With `iterations` set, sampling and search
// planners stop after that many iterations (samples or expansions) instead of by time, and every
// planner is then deterministic for its seed.
struct Budget {
  double time_ms = 200.0;
  std::optional<int64_t> iterations;
};

struct FrontEndRequest {
  const VoxelMap* map = nullptr;  // the inflated planning map (0.1 m cells, 0.3 m inflation)
  Problem problem;
  RobotLimits limits;
  double goal_threshold = 1.0;  // m; a path ending this close to the goal reaches it
  Budget budget;
  uint64_t seed = 1;
};

// A state of a kinodynamic plan, at time t from the start.
struct TimedState {
  double t = 0;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
};

struct FrontEndResult {
  FrontEndStatus status = FrontEndStatus::crash;
  std::string reason;                 // human-readable detail of a failure
  std::vector<Eigen::Vector3d> path;  // waypoints, start first
  std::vector<TimedState> states;     // kinodynamic planners only: the time-parametrised plan
  double length_m = 0;
  double duration_s = 0;   // kinodynamic planners only; 0 for geometric ones
  double time_ms = 0;      // the planner's own time (an external planner's report)
  int64_t expansions = 0;  // nodes expanded or samples drawn
  // External planners: wall time from writing the request to reading the answer.
  std::optional<double> roundtrip_ms;

  bool success() const { return status == FrontEndStatus::solved; }
};

class FrontEnd {
 public:
  virtual ~FrontEnd() = default;
  virtual FrontEndResult plan(const FrontEndRequest& request) = 0;
  // Set-up for plan(request) that is not planning, on the calling thread: working memory sized to
  // the request's map and copies of the map in the planner's own layout (the grid planners'
  // per-cell arrays and padded grid). The runner calls it just before plan(request), outside the
  // front-end's time, so the first plan on a thread is timed as a repeat would be; plan() works
  // without it, paying that set-up inside its own time.
  virtual void prepare(const FrontEndRequest& request) { (void)request; }
};

// Checks shared by every planner before it starts: map present, finite inputs, start and goal
// inside the map and free. Returns a finished failure result, or nothing when all is well.
std::optional<FrontEndResult> check_request(const FrontEndRequest& request);

// Why `path` is not a valid answer to `request` (it must start at the start, end within the goal
// threshold, have finite points and free segments on the planning map), or nothing when it is.
std::optional<std::string> invalid_path_reason(const FrontEndRequest& request,
                                               const std::vector<Eigen::Vector3d>& path);

double path_length(const std::vector<Eigen::Vector3d>& path);

}  // namespace mpb
