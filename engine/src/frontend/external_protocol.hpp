#pragma once
// The messages of the mpbench planner protocol, version 1 (docs/planners.md): what mpbench
// writes (hello, map, plan) and how it reads the planner's answers. Private to mpbench_frontend
// (external back-ends' messages: backend/external_backend.cpp).
#include <string>

#include <nlohmann/json.hpp>

#include "mpbench/frontend/frontend.hpp"

namespace mpb::external {

// kind: "frontend" or "backend".
// The line as a JSON object, or why it is not one.
std::optional<nlohmann::json> parse_object(const std::string& line, std::string& why);

nlohmann::json hello_message(const std::string& planner, const std::string& kind);
// Whether `line` is the planner's hello for our protocol version; the reason when not.
std::optional<std::string> check_hello(const std::string& line);

// The planning map as run lengths over the cells in linear order (x fastest), the first run
// free; `map_id` names it (a content hash, so one map is sent once per process).
struct MapMessage {
  std::string map_id;
  nlohmann::json message;
};
MapMessage map_message(const VoxelMap& map);
std::optional<std::string> check_map_ack(const std::string& line, const std::string& map_id);

nlohmann::json plan_message(int64_t id, const std::string& map_id, const FrontEndRequest& request,
                            const nlohmann::json& params);
// The planner's answer to plan `id` as a front-end result: its status, path, time and
// expansions, or protocol_error with what was wrong. The path is not checked here.
FrontEndResult parse_result(const std::string& line, int64_t id);

}  // namespace mpb::external
