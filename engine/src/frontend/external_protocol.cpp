#include "external_protocol.hpp"

#include <cmath>

#include "mpbench/core/hash.hpp"
#include "mpbench/frontend/external.hpp"
#include "mpbench/frontend/external_session.hpp"

namespace mpb::external {
namespace {

using json = nlohmann::json;

// The statuses a planner may report for itself; mpbench decides crash, protocol_error and
// invalid_path.
std::optional<FrontEndStatus> reported_status(const std::string& s) {
  for (FrontEndStatus status :
       {FrontEndStatus::solved, FrontEndStatus::timeout, FrontEndStatus::no_path,
        FrontEndStatus::expansion_limit, FrontEndStatus::start_in_collision,
        FrontEndStatus::goal_in_collision, FrontEndStatus::invalid_input})
    if (s == to_string(status)) return status;
  return std::nullopt;
}

}  // namespace

std::optional<json> parse_object(const std::string& line, std::string& why) {
  json j = json::parse(line, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) {
    why = "not JSON: '" + line.substr(0, 80) + (line.size() > 80 ? "...'" : "'");
    return std::nullopt;
  }
  if (!j.is_object()) {
    why = "not a JSON object";
    return std::nullopt;
  }
  return j;
}

json hello_message(const std::string& planner, const std::string& kind) {
  return {{"type", "hello"},
          {"protocol", kPlannerProtocolVersion},
          {"kind", kind},
          {"planner", planner}};
}

std::optional<std::string> check_hello(const std::string& line) {
  std::string why;
  auto j = parse_object(line, why);
  if (!j) return "hello: " + why;
  if (j->value("type", "") != "hello")
    return "expected a hello, got type '" + j->value("type", json()).dump() + "'";
  const json version = j->value("protocol", json());
  if (version != kPlannerProtocolVersion)
    return "the planner speaks protocol " + version.dump() + ", mpbench speaks " +
           std::to_string(kPlannerProtocolVersion);
  return std::nullopt;
}

MapMessage map_message(const VoxelMap& map) {
  json runs = json::array();
  const auto& cells = map.occupancy();
  bool occupied = false;
  size_t run = 0;
  for (uint8_t c : cells) {
    if ((c != 0) == occupied) {
      ++run;
      continue;
    }
    runs.push_back(run);
    occupied = !occupied;
    run = 1;
  }
  runs.push_back(run);
  const Eigen::Vector3i& d = map.dims();
  json message{{"type", "map"},
               {"origin", point_json(map.origin())},
               {"resolution", map.resolution()},
               {"dims", json::array({d.x(), d.y(), d.z()})},
               {"runs", std::move(runs)}};
  const std::string id = hex16(fnv1a64(message.dump()));
  message["map_id"] = id;
  return {id, std::move(message)};
}

std::optional<std::string> check_map_ack(const std::string& line, const std::string& map_id) {
  std::string why;
  auto j = parse_object(line, why);
  if (!j) return "map answer: " + why;
  if (j->value("type", "") != "map_ok")
    return "expected map_ok after the map, got " + line.substr(0, 80);
  if (j->value("map_id", "") != map_id) return "map_ok names another map";
  return std::nullopt;
}

json plan_message(int64_t id, const std::string& map_id, const FrontEndRequest& request,
                  const json& params) {
  json budget{{"time_ms", request.budget.time_ms}, {"iterations", nullptr}};
  if (request.budget.iterations) budget["iterations"] = *request.budget.iterations;
  return {{"type", "plan"},
          {"id", id},
          {"map_id", map_id},
          {"start", point_json(request.problem.start)},
          {"goal", point_json(request.problem.goal)},
          {"goal_threshold", request.goal_threshold},
          {"budget", std::move(budget)},
          {"seed", request.seed},
          {"limits", to_json(request.limits)},
          {"params", params}};
}

FrontEndResult parse_result(const std::string& line, int64_t id) {
  FrontEndResult r;
  auto fail = [&](std::string why) {
    r = FrontEndResult{};
    r.status = FrontEndStatus::protocol_error;
    r.reason = std::move(why);
    return r;
  };
  std::string why;
  auto j = parse_answer(line, id, why);
  if (!j) return fail(why);
  const json status = j->value("status", json());
  if (!status.is_string()) return fail("'status' must be a string");
  const auto s = reported_status(status.get<std::string>());
  if (!s) return fail("unknown status '" + status.get<std::string>() + "'");
  r.status = *s;
  const json reason = j->value("reason", json(""));
  if (!reason.is_string()) return fail("'reason' must be a string");
  r.reason = reason.get<std::string>();
  const json time = j->value("time_ms", json());
  if (!time.is_number() || !std::isfinite(time.get<double>()) || time.get<double>() < 0)
    return fail("'time_ms' must be a number >= 0 (the planner's own time)");
  r.time_ms = time.get<double>();
  const json expansions = j->value("expansions", json(0));
  if (!expansions.is_number_integer() || expansions.get<int64_t>() < 0)
    return fail("'expansions' must be an integer >= 0");
  r.expansions = expansions.get<int64_t>();
  const json path = j->value("path", json::array());
  if (!path.is_array()) return fail("'path' must be an array of [x, y, z]");
  r.path.reserve(path.size());
  for (const auto& p : path) {
    if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() ||
        !p[2].is_number())
      return fail("'path' must be an array of [x, y, z]");
    r.path.emplace_back(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  }
  if (r.status == FrontEndStatus::solved) {
    r.length_m = path_length(r.path);
  } else {
    r.path.clear();
  }
  return r;
}

}  // namespace mpb::external
