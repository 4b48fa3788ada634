// External back-ends over the planner protocol (docs/planners.md), against the reference back-end
// tests/backend/external/reference_backend.py: it checks every message mpbench sends (the corridor
// only when the planners file asks for it) and misbehaves on request (mode parameter), so each
// failure reason is produced by a real process.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "db/temp_dir.hpp"
#include "mpbench/backend/external.hpp"
#include "mpbench/backend/registry.hpp"
#include "mpbench/corridor/corridor.hpp"
#include "mpbench/frontend/external.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

json reference_declaration(const std::string& name, bool corridor) {
  return {{"name", name},
          {"kind", "backend"},
          {"command",
           {"python3",
            std::string(MPBENCH_SOURCE_DIR) + "/tests/backend/external/reference_backend.py"}},
          {"corridor", corridor},
          {"timeout_ms", 3000},  // generous: a loaded machine must not turn "ok" into a timeout
          {"params",
           {{{"name", "mode"},
             {"choices",
              {"ok", "crash", "hang", "garbage", "wrong_id", "malformed", "jump", "offstart"}},
             {"default", "ok"}},
            {{"name", "wants_corridor"},
             {"default", corridor ? 1 : 0},
             {"min", 0},
             {"max", 1},
             {"integer", true}}}}};
}

// Registered once per test process (a planners file is loaded once, at start).
void register_reference() {
  static const bool loaded = [] {
    static testing_support::TempDir dir;
    std::ofstream(dir.file("planners.json"))
        << json{{"planners",
                 {reference_declaration("reference_backend", true),
                  reference_declaration("reference_nocorridor", false)}}};
    auto status = load_planners_file(dir.file("planners.json"), backend_names());
    EXPECT_TRUE(status.ok()) << (status.ok() ? "" : status.error().message);
    return status.ok();
  }();
  ASSERT_TRUE(loaded);
}

VoxelMap empty_map(double size_x = 4.0) {
  return VoxelMap::covering(Eigen::Vector3d::Zero(), Eigen::Vector3d(size_x, 2.0, 1.0), 0.1);
}

// A front-end's answer with a bend, so the reference answers with two pieces.
FrontEndResult bent_path() {
  FrontEndResult front;
  front.status = FrontEndStatus::solved;
  front.path = {Eigen::Vector3d(1.05, 0.55, 0.55), Eigen::Vector3d(2.05, 1.45, 0.55),
                Eigen::Vector3d(3.05, 0.55, 0.55)};
  front.length_m = path_length(front.path);
  front.time_ms = 4;
  return front;
}

struct BentProblem {
  VoxelMap map = empty_map();
  FrontEndResult front = bent_path();
  Corridor corridor;
  BackEndRequest request;
  BentProblem() {
    CorridorOptions keep_corners;
    keep_corners.shortcut = false;
    auto c = build_corridor(map, front.path, keep_corners);
    EXPECT_TRUE(c.ok()) << c.error().message;
    corridor = std::move(*c);
    request.map = &map;
    request.corridor = &corridor;
    request.frontend = &front;
    request.problem.start = front.path.front();
    request.problem.goal = front.path.back();
    request.seed = 9;
  }
};

BackEndResult optimize(const std::string& name, const BackEndRequest& request,
                       const std::string& mode = "ok") {
  auto backend = make_backend(name, {{"mode", mode}});
  EXPECT_TRUE(backend.ok()) << backend.error().message;
  return (*backend)->optimize(request);
}

TEST(ExternalBackEnd, TheReferenceAcceptsEveryMessageAndItsTrajectoryIsTheAnalyticOne) {
  register_reference();
  BentProblem p;
  const BackEndResult r = optimize("reference_backend", p.request);
  ASSERT_TRUE(r.success()) << to_string(r.status) << ": " << r.reason;
  EXPECT_EQ(r.time_ms, 0.25);  // the back-end's own report
  EXPECT_EQ(r.cost, 1.5);
  ASSERT_TRUE(r.roundtrip_ms.has_value());
  EXPECT_GT(*r.roundtrip_ms, 0.0);
  ASSERT_EQ(r.trajectory.pieces(), 2);
  // Rest-to-rest quintics through the path's points, each as short as v_max and a_max allow.
  const RobotLimits limits;
  const double L = (p.front.path[1] - p.front.path[0]).norm();
  const double T = std::max(1.875 * L / limits.v_max, std::sqrt(5.7735 * L / limits.a_max));
  EXPECT_NEAR(r.trajectory.piece_duration(0), T, 1e-12);
  EXPECT_NEAR((r.trajectory.position(0) - p.front.path[0]).norm(), 0, 1e-12);
  EXPECT_NEAR((r.trajectory.position(T) - p.front.path[1]).norm(), 0, 1e-12);
  EXPECT_NEAR((r.trajectory.position(T / 2) - (p.front.path[0] + p.front.path[1]) / 2).norm(), 0,
              1e-12);
  EXPECT_NEAR(r.trajectory.velocity(T / 2).norm(), 1.875 * L / T, 1e-9);
  EXPECT_NEAR((r.trajectory.position(r.trajectory.duration()) - p.front.path[2]).norm(), 0, 1e-12);
  // The map is sent once per map and process: "iterations" counts the maps it received.
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(optimize("reference_backend", p.request).iterations, 1);
  const VoxelMap other = empty_map(5.0);
  BackEndRequest on_other = p.request;
  on_other.map = &other;
  EXPECT_EQ(optimize("reference_backend", on_other).iterations, 2);
}

TEST(ExternalBackEnd, TheCorridorIsSentOnlyWhenThePlannersFileAsksForIt) {
  register_reference();
  BentProblem p;
  const BackEndResult with = optimize("reference_nocorridor", p.request);
  EXPECT_TRUE(with.success())
      << with.reason;  // the reference refuses a corridor it did not ask for
  BackEndRequest none = p.request;
  none.corridor = nullptr;
  EXPECT_TRUE(optimize("reference_nocorridor", none).success());
  const BackEndResult missing = optimize("reference_backend", none);
  EXPECT_EQ(missing.status, BackEndStatus::invalid_input);
  EXPECT_NE(missing.reason.find("no corridor"), std::string::npos);
}

TEST(ExternalBackEnd, EachMisbehaviourHasItsReasonAndTheNextProblemRuns) {
  register_reference();
  BentProblem p;
  struct Case {
    const char* mode;
    BackEndStatus status;
    const char* reason;
    bool restarted;  // the process was stopped: the next one received the map afresh
  };
  for (const Case& c :
       {Case{"crash", BackEndStatus::crash, "exited with status 3", true},
        Case{"hang", BackEndStatus::timeout, "was killed", true},
        Case{"garbage", BackEndStatus::protocol_error, "not JSON", true},
        Case{"wrong_id", BackEndStatus::protocol_error, "answers request", true},
        Case{"malformed", BackEndStatus::protocol_error, "trajectory: piece 0", true},
        Case{"jump", BackEndStatus::invalid_trajectory, "position jumps by 0.5 m", false},
        Case{"offstart", BackEndStatus::invalid_trajectory, "begins 0.3 m from the start",
             false}}) {
    const BackEndResult before = optimize("reference_backend", p.request);
    ASSERT_TRUE(before.success()) << c.mode << ": " << before.reason;
    const BackEndResult bad = optimize("reference_backend", p.request, c.mode);
    EXPECT_EQ(bad.status, c.status) << c.mode << ": " << bad.reason;
    EXPECT_NE(bad.reason.find(c.reason), std::string::npos) << c.mode << ": " << bad.reason;
    const BackEndResult next = optimize("reference_backend", p.request);
    EXPECT_TRUE(next.success()) << "after " << c.mode << ": " << next.reason;
    // A restarted process received the map again; a kept one still holds it.
    EXPECT_EQ(next.iterations, c.restarted ? 1 : before.iterations) << "after " << c.mode;
  }
}

TEST(ExternalBackEnd, RegisteredNamesAndParametersReachSpecsAndRefusals) {
  register_reference();
  const auto known = known_backend_names();
  EXPECT_NE(std::find(known.begin(), known.end(), "reference_backend"), known.end());
  const auto builtin = backend_names();
  EXPECT_EQ(std::find(builtin.begin(), builtin.end(), "reference_backend"), builtin.end());
  auto params = backend_params("reference_backend");
  ASSERT_TRUE(params.ok());
  EXPECT_EQ(params->size(), 2u);
  EXPECT_FALSE(make_backend("reference_backend", {{"mode", "explode"}}).ok());
  EXPECT_FALSE(make_backend("unregistered_backend").ok());
  // A back-end is not a front-end.
  EXPECT_FALSE(is_external_frontend("reference_backend"));
}

TEST(ExternalBackEnd, PlannersFileKeysAreCheckedByKind) {
  auto refused = [](json planner, const std::string& words) {
    auto r = parse_planners(json{{"planners", {std::move(planner)}}}, "/tmp");
    ASSERT_FALSE(r.ok()) << "accepted: " << words;
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
  };
  const json ok = reference_declaration("reference_backend", true);
  auto parsed = parse_planners(json{{"planners", {ok}}}, "/tmp");
  ASSERT_TRUE(parsed.ok()) << parsed.error().message;
  EXPECT_EQ(parsed->front().kind, "backend");
  EXPECT_TRUE(parsed->front().corridor);
  EXPECT_EQ(parsed->front().timeout_ms, 3000);
  json j = ok;
  j["grace_ms"] = 10;
  refused(j, "'grace_ms' is for front-ends");
  j = ok;
  j["corridor"] = "yes";
  refused(j, "'corridor' must be true or false");
  j = ok;
  j["kind"] = "optimizer";
  refused(j, "'kind' must be frontend or backend");
  j = ok;
  j["kind"] = "frontend";
  refused(j, "'timeout_ms' is for back-ends");
  // A built-in back-end's name is refused when the file is loaded.
  testing_support::TempDir dir;
  j = ok;
  j["name"] = "gcopter";
  std::ofstream(dir.file("clash.json")) << json{{"planners", {j}}};
  auto clash = load_planners_file(dir.file("clash.json"), backend_names());
  ASSERT_FALSE(clash.ok());
  EXPECT_NE(clash.error().message.find("built-in"), std::string::npos) << clash.error().message;
}

TEST(ExternalTrajectory, JsonRoundTripAndChecks) {
  Trajectory t;
  Trajectory::Coefficients a(3, 3), b(3, 2);
  a << 0, 1, 0.5, 1, 0, 0, 2, 0, 0;  // x = s + s^2 / 2, y = 1, z = 2
  b << 1.5, 2, 1, 0, 2, 0;           // x = 1.5 + 2 s: joins a at s = 1 (x 1.5, v 2)
  t.add_piece(1.0, a);
  t.add_piece(0.5, b);
  auto back = trajectory_from_json(trajectory_to_json(t));
  ASSERT_TRUE(back.ok()) << back.error().message;
  ASSERT_EQ(back->pieces(), 2);
  EXPECT_EQ(back->piece_coefficients(0), a);
  EXPECT_EQ(back->piece_coefficients(1), b);
  EXPECT_EQ(back->duration(), 1.5);

  FrontEndResult front;
  front.path = {Eigen::Vector3d(0, 1, 2), Eigen::Vector3d(2.5, 1, 2)};
  BackEndRequest request;
  request.frontend = &front;
  request.problem.start = front.path.front();
  EXPECT_FALSE(invalid_trajectory_reason(request, t));
  front.path.back().x() = 2.6;
  EXPECT_NE(invalid_trajectory_reason(request, t).value_or("").find("ends 0.1 m"),
            std::string::npos);
  Trajectory kinked;
  b(0, 1) = 1;  // velocity 1 after 2: a kink
  kinked.add_piece(1.0, a);
  kinked.add_piece(0.5, b);
  EXPECT_NE(invalid_trajectory_reason(request, kinked).value_or("").find("velocity jumps by 1"),
            std::string::npos);

  auto value_error = [](json j, const std::string& words) {
    auto r = trajectory_from_json(j);
    ASSERT_FALSE(r.ok()) << j.dump();
    EXPECT_NE(r.error().message.find(words), std::string::npos) << r.error().message;
  };
  value_error({{"pieces", json::array()}}, "no pieces");
  value_error({{"pieces", {{{"duration", 0}, {"coefficients", {{0}, {0}, {0}}}}}}}, "positive");
  value_error({{"pieces", {{{"duration", 700}, {"coefficients", {{0}, {0}, {0}}}}}}},
              "longer than");
  value_error({{"pieces", {{{"duration", 1}, {"coefficients", {{0, 1}, {0}, {0}}}}}}},
              "same number");
  value_error({{"pieces",
                {{{"duration", 1},
                  {"coefficients", json::array({json::array(), json::array(), json::array()})}}}}},
              "1 to 16");
  EXPECT_EQ(trajectory_from_json(json::array()).error().code, "protocol_error");
}

}  // namespace
}  // namespace mpb
