// External back-ends (backend/external.hpp): the optimize request, the answer, the trajectory
// checks. The process, hello and map are the external front-ends' transport
// (frontend/external_session.hpp).
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "mpbench/backend/external.hpp"
#include "mpbench/frontend/external.hpp"
#include "mpbench/frontend/external_session.hpp"
#include "mpbench/trajectory/polynomial.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

const ExternalPlanner* find_backend(const std::string& name) {
  return find_external_planner(name, "backend");
}

// The statuses a back-end may report for itself; mpbench decides crash, timeout,
// protocol_error and invalid_trajectory.
std::optional<BackEndStatus> reported_status(const std::string& s) {
  for (BackEndStatus status :
       {BackEndStatus::solved, BackEndStatus::infeasible, BackEndStatus::max_iterations,
        BackEndStatus::constraint_violation, BackEndStatus::invalid_input})
    if (s == to_string(status)) return status;
  return std::nullopt;
}

json points_json(const std::vector<Eigen::Vector3d>& points) {
  json out = json::array();
  for (const auto& p : points) out.push_back(external::point_json(p));
  return out;
}

json corridor_json(const Corridor& corridor) {
  json polytopes = json::array();
  for (const auto& poly : corridor.polytopes) {
    json rows = json::array();
    for (int i = 0; i < poly.A.rows(); ++i)
      rows.push_back({poly.A(i, 0), poly.A(i, 1), poly.A(i, 2)});
    polytopes.push_back({{"A", std::move(rows)},
                         {"b", std::vector<double>(poly.b.data(), poly.b.data() + poly.b.size())}});
  }
  return {{"polytopes", std::move(polytopes)}, {"path", points_json(corridor.path)}};
}

json optimize_message(int64_t id, const std::string& map_id, const BackEndRequest& request,
                      const ExternalPlanner& planner, const json& params) {
  const FrontEndResult& front = *request.frontend;
  json states = json::array();
  for (const auto& s : front.states)
    states.push_back(
        {s.t, s.p.x(), s.p.y(), s.p.z(), s.v.x(), s.v.y(), s.v.z(), s.a.x(), s.a.y(), s.a.z()});
  return {{"type", "optimize"},
          {"id", id},
          {"map_id", map_id},
          {"start", external::point_json(request.problem.start)},
          {"goal", external::point_json(request.problem.goal)},
          {"path", points_json(front.path)},
          {"frontend",
           {{"time_ms", front.time_ms}, {"duration_s", front.duration_s}, {"states", states}}},
          {"corridor", planner.corridor ? corridor_json(*request.corridor) : json(nullptr)},
          {"budget", {{"time_ms", planner.timeout_ms}}},
          {"seed", request.seed},
          {"limits", to_json(request.limits)},
          {"params", params}};
}

BackEndResult failed(BackEndStatus status, std::string reason) {
  BackEndResult r;
  r.status = status;
  r.reason = std::move(reason);
  return r;
}

// The back-end's answer to request `id`: its status, trajectory, time, iterations and cost, or
// protocol_error / invalid_trajectory with what was wrong. The ends are not checked here.
BackEndResult parse_answer(const std::string& line, int64_t id) {
  std::string why;
  auto j = external::parse_answer(line, id, why);
  if (!j) return failed(BackEndStatus::protocol_error, why);
  BackEndResult r;
  const json status = j->value("status", json());
  if (!status.is_string())
    return failed(BackEndStatus::protocol_error, "'status' must be a string");
  const auto s = reported_status(status.get<std::string>());
  if (!s)
    return failed(BackEndStatus::protocol_error,
                  "unknown status '" + status.get<std::string>() + "'");
  r.status = *s;
  const json reason = j->value("reason", json(""));
  if (!reason.is_string())
    return failed(BackEndStatus::protocol_error, "'reason' must be a string");
  r.reason = reason.get<std::string>();
  const json time = j->value("time_ms", json());
  if (!time.is_number() || !std::isfinite(time.get<double>()) || time.get<double>() < 0)
    return failed(BackEndStatus::protocol_error,
                  "'time_ms' must be a number >= 0 (the back-end's own time)");
  r.time_ms = time.get<double>();
  const json iterations = j->value("iterations", json(0));
  if (!iterations.is_number_integer() || iterations.get<int64_t>() < 0 ||
      iterations.get<int64_t>() > std::numeric_limits<int>::max())
    return failed(BackEndStatus::protocol_error, "'iterations' must be an integer >= 0");
  r.iterations = static_cast<int>(iterations.get<int64_t>());
  for (auto [key, into] :
       {std::pair{"cost", &r.cost}, std::pair{"max_violation", &r.max_violation}}) {
    const json v = j->value(key, json(0.0));
    if (!v.is_number())
      return failed(BackEndStatus::protocol_error, std::string("'") + key + "' must be a number");
    *into = v.get<double>();
  }
  if (r.status != BackEndStatus::solved) return r;
  if (!j->contains("trajectory"))
    return failed(BackEndStatus::protocol_error, "a solved answer needs a 'trajectory'");
  auto trajectory = trajectory_from_json((*j)["trajectory"]);
  if (!trajectory) {
    BackEndResult bad =
        failed(trajectory.error().code == "protocol_error" ? BackEndStatus::protocol_error
                                                           : BackEndStatus::invalid_trajectory,
               trajectory.error().message);
    bad.time_ms = r.time_ms;
    return bad;
  }
  r.trajectory = std::move(*trajectory);
  return r;
}

BackEndStatus status_of(external::Failure::Kind kind) {
  switch (kind) {
    case external::Failure::Kind::crash:
      return BackEndStatus::crash;
    case external::Failure::Kind::timeout:
      return BackEndStatus::timeout;
    case external::Failure::Kind::protocol_error:
      return BackEndStatus::protocol_error;
  }
  return BackEndStatus::crash;
}

class ExternalBackEnd : public BackEnd {
 public:
  ExternalBackEnd(const ExternalPlanner& planner, json params)
      : planner_(planner), params_(std::move(params)) {}

  BackEndResult optimize(const BackEndRequest& request) override {
    if (!request.map || request.map->cell_count() == 0)
      return failed(BackEndStatus::invalid_input, "no map");
    if (!request.frontend || request.frontend->path.size() < 2)
      return failed(BackEndStatus::invalid_input, "no front-end path");
    if (planner_.corridor && !request.corridor)
      return failed(BackEndStatus::invalid_input, "no corridor");
    if (auto e = request.limits.invalid()) return failed(BackEndStatus::invalid_input, *e);
    external::Session& s = external::session_of(planner_.name);
    if (auto f = s.prepare(planner_, *request.map)) return failed(status_of(f->kind), f->reason);
    const int64_t id = s.next_id();
    const external::Exchange x = s.exchange(
        optimize_message(id, s.map_id(), request, planner_, params_).dump(), planner_.timeout_ms);
    if (x.failure) {
      BackEndResult r = failed(status_of(x.failure->kind), x.failure->reason);
      r.roundtrip_ms = x.roundtrip_ms;
      return r;
    }
    BackEndResult r = parse_answer(x.line, id);
    r.roundtrip_ms = x.roundtrip_ms;
    if (r.status == BackEndStatus::protocol_error) {
      s.drop();  // it broke the protocol: the next problem starts a new process
      return r;
    }
    if (r.success())
      if (auto bad = invalid_trajectory_reason(request, r.trajectory)) {
        r.status = BackEndStatus::invalid_trajectory;
        r.reason = *bad;
      }
    return r;
  }

 private:
  const ExternalPlanner& planner_;
  json params_;
};

std::string metres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

}  // namespace

std::vector<std::string> external_backend_names() {
  return external_planner_names("backend");
}

bool is_external_backend(const std::string& name) {
  return find_backend(name) != nullptr;
}

Result<ParamSpecs> external_backend_params(const std::string& name) {
  const ExternalPlanner* p = find_backend(name);
  if (!p) return invalid_argument("unknown external back-end '" + name + "'");
  return p->params;
}

Result<std::unique_ptr<BackEnd>> make_external_backend(const std::string& name,
                                                       const json& params) {
  const ExternalPlanner* p = find_backend(name);
  if (!p) return invalid_argument("unknown external back-end '" + name + "'");
  auto values = resolve_params(p->params, params, name);
  if (!values) return values.error();
  return std::unique_ptr<BackEnd>(std::make_unique<ExternalBackEnd>(*p, values->to_json()));
}

Result<Trajectory> trajectory_from_json(const json& j) {
  auto shape = [](std::string why) { return Error{"protocol_error", "trajectory: " + why}; };
  auto value = [](std::string why) { return Error{"invalid_trajectory", std::move(why)}; };
  if (!j.is_object() || !j.contains("pieces") || !j["pieces"].is_array())
    return shape("must be {\"pieces\": [...]}");
  const json& pieces = j["pieces"];
  if (pieces.empty()) return value("no pieces");
  if (pieces.size() > kMaxExternalPieces)
    return value(std::to_string(pieces.size()) + " pieces, at most " +
                 std::to_string(kMaxExternalPieces));
  Trajectory out;
  for (size_t i = 0; i < pieces.size(); ++i) {
    const std::string at = "piece " + std::to_string(i);
    const json& p = pieces[i];
    if (!p.is_object() || !p.contains("duration") || !p["duration"].is_number() ||
        !p.contains("coefficients") || !p["coefficients"].is_array())
      return shape(at + " must be {\"duration\": T, \"coefficients\": [[x..], [y..], [z..]]}");
    const double duration = p["duration"].get<double>();
    if (!std::isfinite(duration) || !(duration > 0))
      return value(at + ": the duration must be a positive number");
    const json& c = p["coefficients"];
    if (c.size() != 3) return shape(at + ": coefficients are three rows (x, y, z)");
    const size_t n = c[0].is_array() ? c[0].size() : 0;
    if (n == 0 || n > kMaxExternalCoefficients)
      return value(at + ": 1 to " + std::to_string(kMaxExternalCoefficients) +
                   " coefficients per axis");
    Trajectory::Coefficients m(3, static_cast<Eigen::Index>(n));
    for (int axis = 0; axis < 3; ++axis) {
      if (!c[axis].is_array() || c[axis].size() != n)
        return shape(at + ": every axis needs the same number of coefficients");
      for (size_t k = 0; k < n; ++k) {
        if (!c[axis][k].is_number()) return shape(at + ": coefficients must be numbers");
        m(axis, static_cast<Eigen::Index>(k)) = c[axis][k].get<double>();
      }
    }
    if (!m.allFinite()) return value(at + ": a coefficient is not finite");
    out.add_piece(duration, m);
    if (out.duration() > kMaxExternalDuration_s)
      return value("longer than " + metres(kMaxExternalDuration_s) + " s");
  }
  return out;
}

json trajectory_to_json(const Trajectory& trajectory) {
  json pieces = json::array();
  for (int i = 0; i < trajectory.pieces(); ++i) {
    const auto& c = trajectory.piece_coefficients(i);
    json rows = json::array();
    for (int axis = 0; axis < 3; ++axis) {
      json row = json::array();
      for (Eigen::Index k = 0; k < c.cols(); ++k) row.push_back(c(axis, k));
      rows.push_back(std::move(row));
    }
    pieces.push_back({{"duration", trajectory.piece_duration(i)}, {"coefficients", rows}});
  }
  return {{"pieces", std::move(pieces)}};
}

std::optional<std::string> invalid_trajectory_reason(const BackEndRequest& request,
                                                     const Trajectory& trajectory) {
  if (trajectory.empty()) return "an empty trajectory";
  const double tol = kExternalEndpointTolerance_m;
  const double off_start = (trajectory.position(0) - request.problem.start).norm();
  if (!(off_start <= tol)) return "it begins " + metres(off_start) + " m from the start";
  // A jump in position or velocity cannot be flown (it needs infinite velocity or acceleration)
  // and the trial's sampled limit checks could step over it.
  constexpr double kJoinTolerance = 1e-3;  // m and m/s
  for (int i = 1; i < trajectory.pieces(); ++i) {
    const auto& before = trajectory.piece_coefficients(i - 1);
    const auto& after = trajectory.piece_coefficients(i);
    const double T = trajectory.piece_duration(i - 1);
    const double dp =
        (polynomial_derivative(before, T, 0) - polynomial_derivative(after, 0, 0)).norm();
    const double dv =
        (polynomial_derivative(before, T, 1) - polynomial_derivative(after, 0, 1)).norm();
    if (!(dp <= kJoinTolerance))
      return "position jumps by " + metres(dp) + " m between pieces " + std::to_string(i - 1) +
             " and " + std::to_string(i);
    if (!(dv <= kJoinTolerance))
      return "velocity jumps by " + metres(dv) + " m/s between pieces " + std::to_string(i - 1) +
             " and " + std::to_string(i);
  }
  if (request.frontend && !request.frontend->path.empty()) {
    const double off_end =
        (trajectory.position(trajectory.duration()) - request.frontend->path.back()).norm();
    if (!(off_end <= tol))
      return "it ends " + metres(off_end) + " m from the end of the front-end's path";
  }
  return std::nullopt;
}

}  // namespace mpb
