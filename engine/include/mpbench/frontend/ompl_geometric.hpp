#pragma once
// Every geometric planner of OMPL 1.5 by name: "ompl:RRTConnect", "ompl:KPIECE1",
// "ompl:PRMstar", "ompl:EST", ... on the same R^3 problem as the built-in RRT* (states are
// positions in the map's box, exact voxel checks on the inflated map, the goal is the ball of
// `goal_threshold`, path length as the objective). Each planner's parameters are the ones OMPL
// itself declares (Planner::params(): name, default, range suggestion), read from a planner
// instance, so they are OMPL's names, defaults and ranges (docs/planners.md, "Every
// OMPL geometric planner"). Only values that differ from OMPL's default are set on the planner.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/frontend/frontend.hpp"

namespace mpb {

inline constexpr std::string_view kOmplPrefix = "ompl:";

// "ompl:RRT", "ompl:RRTConnect", ... in OMPL's folder order.
const std::vector<std::string>& ompl_geometric_names();
bool is_ompl_geometric_name(std::string_view name);
// The planner's declared parameters; an error for a name that is not one of ours.
Result<ParamSpecs> ompl_geometric_params(const std::string& name);
Result<std::unique_ptr<FrontEnd>> make_ompl_geometric(const std::string& name,
                                                      const nlohmann::json& params);

}  // namespace mpb
