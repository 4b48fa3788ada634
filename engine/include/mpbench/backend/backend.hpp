#pragma once
// The back-end stage (paper, section IV-B): a dynamically feasible trajectory from the corridor
// and the front-end's plan. Every back-end returns the same Trajectory type.
#include <optional>
#include <string>
#include <string_view>

#include "mpbench/core/robot.hpp"
#include "mpbench/corridor/corridor.hpp"
#include "mpbench/frontend/frontend.hpp"
#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

enum class BackEndStatus {
  solved,
  infeasible,            // the solver converged but the result breaks a limit or the corridor
  max_iterations,        // stopped at the iteration cap before converging
  constraint_violation,  // converged with a constraint violation above tolerance
  invalid_input,         // empty corridor, zero duration, NaN ...
  crash,                 // the back-end threw (or an external back-end's process died)
  timeout,               // an external back-end gave no answer within its timeout_ms
  protocol_error,        // an external back-end answered something that is not the protocol
  invalid_trajectory,    // an external back-end's trajectory is malformed or misses its ends
};
std::string_view to_string(BackEndStatus status);

struct BackEndRequest {
  const VoxelMap* map = nullptr;  // the inflated planning map
  const Corridor* corridor = nullptr;
  const FrontEndResult* frontend = nullptr;  // path, and states for kinodynamic front-ends
  Problem problem;
  RobotLimits limits;
  uint64_t seed = 1;
};

struct BackEndResult {
  BackEndStatus status = BackEndStatus::crash;
  std::string reason;
  Trajectory trajectory;
  double time_ms = 0;
  int iterations = 0;
  double cost = 0;
  double max_violation = 0;  // largest constraint violation of the returned trajectory
  // External back-ends: wall time from writing the request to reading the answer (time_ms is
  // the back-end's own report).
  std::optional<double> roundtrip_ms;

  bool success() const { return status == BackEndStatus::solved; }
};

class BackEnd {
 public:
  virtual ~BackEnd() = default;
  virtual BackEndResult optimize(const BackEndRequest& request) = 0;
};

}  // namespace mpb
