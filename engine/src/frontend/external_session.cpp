#include "mpbench/frontend/external_session.hpp"

#include <cmath>
#include <cstdio>
#include <map>

#include "external_protocol.hpp"
#include "mpbench/core/stopwatch.hpp"

namespace mpb::external {
namespace {

using json = nlohmann::json;

// An answer line may hold a long path or trajectory, never more (a planner cannot make us
// allocate more).
constexpr size_t kMaxAnswerBytes = 16u << 20;

}  // namespace

const char* to_string(Failure::Kind kind) {
  switch (kind) {
    case Failure::Kind::crash:
      return "crash";
    case Failure::Kind::timeout:
      return "timeout";
    case Failure::Kind::protocol_error:
      return "protocol_error";
  }
  return "crash";
}

Failure Session::broken(Failure::Kind kind, std::string reason) {
  drop();
  return {kind, std::move(reason)};
}

void Session::drop() {
  process_.stop();
  map_id_.clear();
}

// After the planner closed its output: how it ended, waiting a second for it to end.
Failure Session::died(const std::string& when) {
  return broken(Failure::Kind::crash,
                "the planner process " + process_.ended_how(1000) + " " + when);
}

std::optional<Failure> Session::read(std::string& line, double timeout_ms,
                                     const std::string& when) {
  switch (process_.read_line(line, timeout_ms, kMaxAnswerBytes)) {
    case ChildProcess::Read::line:
      return std::nullopt;
    case ChildProcess::Read::closed:
      return died(when);
    case ChildProcess::Read::too_long:
      return broken(Failure::Kind::protocol_error, "an answer line is longer than " +
                                                       std::to_string(kMaxAnswerBytes >> 20) +
                                                       " MiB " + when);
    case ChildProcess::Read::timeout:
      break;
  }
  char ms[32];
  std::snprintf(ms, sizeof ms, "%.0f", timeout_ms);
  return broken(Failure::Kind::timeout,
                std::string("no answer within ") + ms + " ms " + when + "; the process was killed");
}

std::optional<Failure> Session::prepare(const ExternalPlanner& planner, const VoxelMap& map) {
  std::string why, line;
  if (!process_.running()) {
    map_id_.clear();
    if (!process_.start({planner.command, "", planner.directory, /*search_path=*/true,
                         /*nonblocking=*/true},
                        why))
      return broken(Failure::Kind::crash, why);
    if (!process_.write_line(hello_message(planner.name, planner.kind).dump(), planner.startup_ms,
                             why))
      return died("at start (" + why + ")");
    if (auto failed = read(line, planner.startup_ms, "to the hello")) return failed;
    if (auto bad = check_hello(line)) return broken(Failure::Kind::protocol_error, *bad);
  }
  MapMessage m = map_message(map);
  if (map_id_ == m.map_id) return std::nullopt;
  if (!process_.write_line(m.message.dump(), planner.startup_ms, why))
    return died("while reading the map (" + why + ")");
  if (auto failed = read(line, planner.startup_ms, "to the map")) return failed;
  if (auto bad = check_map_ack(line, m.map_id)) return broken(Failure::Kind::protocol_error, *bad);
  map_id_ = m.map_id;
  return std::nullopt;
}

Exchange Session::exchange(const std::string& request, double limit_ms) {
  Exchange x;
  const Stopwatch round_trip;
  std::string why;
  if (!process_.write_line(request, limit_ms, why)) {
    x.failure = died("before the request (" + why + ")");
    return x;
  }
  x.failure = read(x.line, limit_ms, "to the request");
  x.roundtrip_ms = round_trip.elapsed_ms();
  return x;
}

Session& session_of(const std::string& name) {
  thread_local std::map<std::string, Session> sessions;
  return sessions[name];
}

std::optional<json> parse_answer(const std::string& line, int64_t id, std::string& why) {
  auto j = parse_object(line, why);
  if (!j) return std::nullopt;
  if (j->value("type", "") != "result") {
    why = "expected a result, got " + line.substr(0, 80);
    return std::nullopt;
  }
  if (j->value("id", json()) != id) {
    why = "the result answers request " + j->value("id", json()).dump() + ", not " +
          std::to_string(id);
    return std::nullopt;
  }
  return j;
}

json point_json(const Eigen::Vector3d& p) {
  return json::array({p.x(), p.y(), p.z()});
}

std::optional<Eigen::Vector3d> point_from_json(const json& p) {
  if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number())
    return std::nullopt;
  const Eigen::Vector3d v(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  if (!v.allFinite()) return std::nullopt;
  return v;
}

}  // namespace mpb::external
