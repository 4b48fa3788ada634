#include "mpbench/frontend/frontend.hpp"

namespace mpb {

std::string_view to_string(FrontEndStatus status) {
  switch (status) {
    case FrontEndStatus::solved:
      return "solved";
    case FrontEndStatus::timeout:
      return "timeout";
    case FrontEndStatus::no_path:
      return "no_path";
    case FrontEndStatus::expansion_limit:
      return "expansion_limit";
    case FrontEndStatus::start_in_collision:
      return "start_in_collision";
    case FrontEndStatus::goal_in_collision:
      return "goal_in_collision";
    case FrontEndStatus::invalid_input:
      return "invalid_input";
    case FrontEndStatus::crash:
      return "crash";
    case FrontEndStatus::protocol_error:
      return "protocol_error";
    case FrontEndStatus::invalid_path:
      return "invalid_path";
  }
  return "crash";
}

std::optional<FrontEndResult> check_request(const FrontEndRequest& request) {
  auto fail = [](FrontEndStatus status, std::string reason) {
    FrontEndResult r;
    r.status = status;
    r.reason = std::move(reason);
    return r;
  };
  if (!request.map || request.map->cell_count() == 0)
    return fail(FrontEndStatus::invalid_input, "no map");
  if (!request.problem.start.allFinite() || !request.problem.goal.allFinite())
    return fail(FrontEndStatus::invalid_input, "start or goal is not finite");
  if (!(request.goal_threshold >= 0))
    return fail(FrontEndStatus::invalid_input, "bad goal threshold");
  if (auto e = request.limits.invalid()) return fail(FrontEndStatus::invalid_input, *e);
  const VoxelMap& map = *request.map;
  if (!map.contains(request.problem.start))
    return fail(FrontEndStatus::start_in_collision, "start is outside the map");
  if (map.blocked(request.problem.start))
    return fail(FrontEndStatus::start_in_collision, "start is inside an inflated obstacle");
  if (!map.contains(request.problem.goal))
    return fail(FrontEndStatus::goal_in_collision, "goal is outside the map");
  if (map.blocked(request.problem.goal))
    return fail(FrontEndStatus::goal_in_collision, "goal is inside an inflated obstacle");
  return std::nullopt;
}

std::optional<std::string> invalid_path_reason(const FrontEndRequest& request,
                                               const std::vector<Eigen::Vector3d>& path) {
  if (path.size() < 2) return "a path needs at least two points";
  for (size_t k = 0; k < path.size(); ++k)
    if (!path[k].allFinite()) return "point " + std::to_string(k) + " is not finite";
  if ((path.front() - request.problem.start).norm() > 1e-6)
    return "the path does not begin at the start";
  if ((path.back() - request.problem.goal).norm() > request.goal_threshold + 1e-6)
    return "the path ends outside the goal region";
  for (size_t k = 1; k < path.size(); ++k)
    if (!request.map->segment_free(path[k - 1], path[k]))
      return "segment " + std::to_string(k) + " crosses an obstacle of the planning map";
  return std::nullopt;
}

double path_length(const std::vector<Eigen::Vector3d>& path) {
  double length = 0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

}  // namespace mpb
