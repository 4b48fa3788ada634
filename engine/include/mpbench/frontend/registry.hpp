#pragma once
// Front-ends by name. Adding a planner is one file pair plus one line in registry.cpp.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/frontend/frontend.hpp"

namespace mpb {

std::vector<std::string> frontend_names();  // the built-ins in registry order, "astar" included
// Every name a spec may use: the built-ins, OMPL's geometric planners ("ompl:RRTConnect", ...)
// and the external planners of the operator's planners file (external.hpp).
std::vector<std::string> known_frontend_names();
// The planner's declared parameters (empty list when it takes none); error for unknown names.
Result<ParamSpecs> frontend_params(const std::string& name);
// `params` is resolved against the declared specs: unknown keys and bad values are errors.
Result<std::unique_ptr<FrontEnd>> make_frontend(const std::string& name,
                                                const nlohmann::json& params = nullptr);

}  // namespace mpb
