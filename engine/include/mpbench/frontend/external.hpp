#pragma once
// External front-ends (and, through the same planners file and transport, back-ends:
// backend/external.hpp): any executable that speaks the mpbench planner protocol (JSON lines over
// stdin/stdout, docs/planners.md) plans like a built-in one. The operator declares them in a
// planners file, loaded once at start by `mpbench run/plan --planners FILE` and
// `mpbench serve --planners FILE`; nothing else ever starts a command, so an API client can only
// name a planner the operator registered.
//
// One long-lived process per planner and worker thread: the map is sent once per map, then one
// request per problem. A process that crashes, hangs past its budget plus its grace period or
// answers outside the protocol fails that problem with its own status (crash, timeout,
// protocol_error) and is started again for the next one; an answer whose path misses the start
// or goal or crosses an obstacle is invalid_path.
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/frontend/frontend.hpp"

namespace mpb {

inline constexpr int kPlannerProtocolVersion = 1;

struct ExternalPlanner {
  std::string name;                     // as specs name it; not a built-in or "ompl:" name
  std::string kind = "frontend";        // "frontend" or "backend" (backend/external.hpp)
  std::vector<std::string> command;     // argv; argv[0] found on PATH when it has no '/'
  std::string directory;                // working directory (the planners file's folder)
  ParamSpecs params;                    // sent resolved with every request
  double grace_ms = 1000;               // an answer may come this long after the budget
  double startup_ms = 10000;            // the hello must come within this after the start
  double iteration_timeout_ms = 60000;  // the wait for an answer under an iteration budget
  double timeout_ms = 10000;            // back-ends: the wait for an answer
  bool corridor = false;                // back-ends: send the safe flight corridor
};

// Parses a planners file's JSON ({"planners": [{...}, ...]}, docs/planners.md); relative
// directories are taken from `base_dir`. Errors name the planner and the key.
Result<std::vector<ExternalPlanner>> parse_planners(const nlohmann::json& j,
                                                    const std::string& base_dir);
// Reads and parses the file, then registers its planners for this process (once: a second call
// is an error, so a running server's set never changes). Built-in front-end names and
// `reserved` (the built-in back-ends', which this area cannot see) are refused.
Status load_planners_file(const std::string& path, const std::vector<std::string>& reserved = {});
// The file given to load_planners_file as an absolute path ("" when none), for child processes.
const std::string& planners_file_path();

// A registered planner of `kind` ("frontend" or "backend"), or null; valid for the process's life.
const ExternalPlanner* find_external_planner(const std::string& name, const std::string& kind);
std::vector<std::string> external_planner_names(const std::string& kind);

// The registered external front-ends.
std::vector<std::string> external_frontend_names();
bool is_external_frontend(const std::string& name);
Result<ParamSpecs> external_frontend_params(const std::string& name);
Result<std::unique_ptr<FrontEnd>> make_external_frontend(const std::string& name,
                                                         const nlohmann::json& params);

}  // namespace mpb
