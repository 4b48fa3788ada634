#pragma once
// External back-ends: an executable declared in the operator's planners file with kind "backend"
// (frontend/external.hpp, docs/planners.md) optimises like a built-in back-end. It speaks the
// same JSON-lines protocol as external front-ends over the same transport (one long-lived
// process per planner and worker thread, the map once per map): one "optimize" request per
// problem with the front-end's path (and a kinodynamic front-end's states), the corridor when the
// planner asks for it, limits, budget and seed; the answer is a piecewise polynomial that the
// trial checks and flies exactly as a built-in back-end's trajectory (collision, limits,
// simulator). Failures mpbench decides: crash, timeout, protocol_error, invalid_trajectory.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/backend/backend.hpp"
#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"

namespace mpb {

std::vector<std::string> external_backend_names();
bool is_external_backend(const std::string& name);
Result<ParamSpecs> external_backend_params(const std::string& name);
Result<std::unique_ptr<BackEnd>> make_external_backend(const std::string& name,
                                                       const nlohmann::json& params);

// Largest answers an external back-end may give: pieces, and polynomial degree + 1.
inline constexpr size_t kMaxExternalPieces = 10000;
inline constexpr size_t kMaxExternalCoefficients = 16;
inline constexpr double kMaxExternalDuration_s = 600;  // the simulator flies it: bounded work
// m; an external trajectory must begin this close to the start and end this close to the end
// of the front-end's path.
inline constexpr double kExternalEndpointTolerance_m = 0.01;

// The "trajectory" of an answer ({"pieces": [{"duration": T, "coefficients": [[x0..xd],
// [y0..yd], [z0..zd]]}, ...]}, ascending powers of the time since the piece began), or why it is
// malformed.
Result<Trajectory> trajectory_from_json(const nlohmann::json& j);
nlohmann::json trajectory_to_json(const Trajectory& trajectory);
// Why `trajectory` cannot be flown as the answer to `request` (it must begin at the start, end
// at the front-end path's end and be continuous in position and velocity between pieces), or
// nothing when it can. Collisions and limits are the trial's checks, as for built-in back-ends.
std::optional<std::string> invalid_trajectory_reason(const BackEndRequest& request,
                                                     const Trajectory& trajectory);

}  // namespace mpb
