// The worked back-end examples (examples/python_backend, examples/cpp_backend) end to end:
// `mpbench run --planners FILE` on a small experiment with JPS paths, beside GCOPTER on the same
// paths; every answer within the protocol, every trajectory checked and flown in the simulator
// like a built-in back-end's. The C++ example's profile is also checked against its closed form.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/temp_dir.hpp"

namespace {

using json = nlohmann::json;

const std::string kExamples = std::string(MPBENCH_SOURCE_DIR) + "/examples";
constexpr double kVMax = 3.0;  // the default robot
constexpr double kAMax = 2.0;

// Runs a small JPS experiment with `backend` (declared as in examples/planners.json, its command
// replaced by `command` when given) beside GCOPTER; the result lines.
std::vector<json> run_beside_gcopter(mpb::testing_support::TempDir& dir, const std::string& backend,
                                     const std::string& command) {
  json planners;
  std::ifstream(kExamples + "/planners.json") >> planners;
  json mine = {{"planners", json::array()}};
  for (auto& p : planners["planners"])
    if (p["name"] == backend) {
      p["directory"] = kExamples;
      if (!command.empty()) p["command"] = {command};
      mine["planners"].push_back(p);
    }
  EXPECT_EQ(mine["planners"].size(), 1u);
  std::ofstream(dir.file("planners.json")) << mine;
  // An iteration budget: the paths do not depend on the machine's load.
  const json spec = {{"name", "example-backend"},
                     {"seed", 5},
                     {"maps", {{{"kind", "obstacle"}, {"count", 2}}}},
                     {"problems_per_map", 2},
                     {"frontends", {"jps"}},
                     {"backends", {backend, "gcopter"}},
                     {"budget_iters", 2000000},
                     {"threads", 2}};
  std::ofstream(dir.file("spec.json")) << spec;
  const std::string cmd = std::string(MPBENCH_BINARY) + " run " + dir.file("spec.json") +
                          " --planners " + dir.file("planners.json") + " --quiet --out " +
                          dir.file("out.jsonl") + " 2>" + dir.file("err.txt");
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::vector<json> lines;
  std::ifstream in(dir.file("out.jsonl"));
  for (std::string line; std::getline(in, line);) lines.push_back(json::parse(line));
  return lines;
}

// The checks both examples pass: every answer valid, never faster than 0.8 v_max (their default
// speed_fraction), never sooner than the straight line at full speed, flown by the simulator.
void expect_flown_beside_gcopter(const std::vector<json>& lines, const std::string& backend) {
  std::map<std::string, int> trials, optimised, flown;
  for (const json& t : lines) {
    const std::string be = t["backend"];
    ++trials[be];
    if (t["frontend_success"] != true) continue;
    if (be == "gcopter") {
      EXPECT_TRUE(t["backend_roundtrip_ms"].is_null());
      continue;
    }
    EXPECT_TRUE(t["backend_roundtrip_ms"].is_number()) << t;
    EXPECT_EQ(t["backend_success"], true) << t["backend_reason"];
    if (t["backend_success"] != true) continue;
    ++optimised[be];
    EXPECT_GE(t["backend_roundtrip_ms"].get<double>(), t["backend_ms"].get<double>()) << t;
    EXPECT_LE(t["max_speed"].get<double>(), 0.8 * kVMax + 1e-6) << t;
    double crow = 0;
    for (int k = 0; k < 3; ++k)
      crow += std::pow(t["goal"][k].get<double>() - t["start"][k].get<double>(), 2);
    crow = std::sqrt(crow) - t["goal_threshold"].get<double>();
    EXPECT_GE(t["duration_s"].get<double>(), crow / kVMax) << t;
    EXPECT_TRUE(t["tracking_error_m"].is_number()) << "the simulator flew it: " << t;
    if (t["success"] == true) ++flown[be];
  }
  EXPECT_EQ(trials[backend], 4);
  EXPECT_EQ(trials["gcopter"], 4);
  EXPECT_GE(optimised[backend], 1);
  EXPECT_GE(flown[backend], 1);
}

TEST(ExternalBackEndExample, TheTrapezoidTrackerFliesBesideGcopter) {
  mpb::testing_support::TempDir dir;
  expect_flown_beside_gcopter(run_beside_gcopter(dir, "example_python_trapezoid", ""),
                              "example_python_trapezoid");
}

TEST(ExternalBackEndExample, TheCppMinimumJerkBackEndFliesBesideGcopter) {
  mpb::testing_support::TempDir dir;
  const auto lines = run_beside_gcopter(dir, "example_cpp_minjerk", MPBENCH_EXAMPLE_CPP_BACKEND);
  expect_flown_beside_gcopter(lines, "example_cpp_minjerk");
  // Its pieces are smooth quintics: a finite, non-zero jerk integral (a piecewise quadratic such
  // as the trapezoid tracker's has none).
  for (const json& t : lines) {
    if (t["backend"] != "example_cpp_minjerk" || t["backend_success"] != true) continue;
    EXPECT_GT(t["jerk_integral"].get<double>(), 0) << t;
  }
}

// One rest-to-rest segment of length L: the shortest minimum-jerk duration within the limits is
// max(15/8 L / v, sqrt(10/sqrt(3) L / a)), and the quintic's coefficients are L (10, -15, 6) / T^k.
TEST(ExternalBackEndExample, TheCppMinimumJerkSegmentMatchesItsClosedForm) {
  mpb::testing_support::TempDir dir;
  const double length = 3.0, v = 0.5 * kVMax, a = 0.25 * kAMax;
  const json limits = {{"v_max", kVMax}, {"a_max", kAMax}};
  const json hello = {{"type", "hello"}, {"protocol", 1}, {"kind", "backend"}, {"planner", "x"}};
  json optimize = {{"type", "optimize"},
                   {"id", 4},
                   {"map_id", "m"},
                   {"start", {0.5, 0.5, 0.5}},
                   {"goal", {0.5 + length, 0.5, 0.5}},
                   {"path", {{0.5, 0.5, 0.5}, {2.0, 0.5, 0.5}, {0.5 + length, 0.5, 0.5}}},
                   {"frontend", {{"time_ms", 1}, {"duration_s", 0}, {"states", json::array()}}},
                   {"corridor", nullptr},
                   {"budget", {{"time_ms", 1000}}},
                   {"seed", 1},
                   {"limits", limits},
                   {"params", {{"speed_fraction", 0.5}, {"accel_fraction", 0.25}}}};
  std::ofstream(dir.file("in.jsonl")) << hello.dump() << "\n"
                                      << json{{"type", "later_message"}}.dump() << "\n"
                                      << optimize.dump() << "\n";
  const std::string cmd = std::string(MPBENCH_EXAMPLE_CPP_BACKEND) + " <" + dir.file("in.jsonl") +
                          " >" + dir.file("out.jsonl");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(dir.file("out.jsonl"));
  std::vector<json> answers;
  for (std::string line; std::getline(in, line);) answers.push_back(json::parse(line));
  ASSERT_EQ(answers.size(), 2u) << "an unknown message type gets no answer";
  EXPECT_EQ(answers[0]["protocol"], 1);
  const json& r = answers[1];
  EXPECT_EQ(r["id"], 4);
  ASSERT_EQ(r["status"], "solved") << r;
  EXPECT_GE(r["time_ms"].get<double>(), 0);
  // The collinear middle point is merged: one piece over the whole length.
  ASSERT_EQ(r["trajectory"]["pieces"].size(), 1u) << r;
  const json& piece = r["trajectory"]["pieces"][0];
  const double T = piece["duration"];
  const double expected =
      std::max(15.0 / 8.0 * length / v, std::sqrt(10 / std::sqrt(3.0) * length / a));
  EXPECT_NEAR(T, expected, 1e-12);
  EXPECT_NEAR(r["cost"].get<double>(), expected, 1e-12);
  const json& x = piece["coefficients"][0];
  ASSERT_EQ(x.size(), 6u);
  EXPECT_NEAR(x[0].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(x[1].get<double>(), 0.0);
  EXPECT_EQ(x[2].get<double>(), 0.0);
  EXPECT_NEAR(x[3].get<double>(), 10 * length / std::pow(T, 3), 1e-12);
  EXPECT_NEAR(x[4].get<double>(), -15 * length / std::pow(T, 4), 1e-12);
  EXPECT_NEAR(x[5].get<double>(), 6 * length / std::pow(T, 5), 1e-12);
  // Sampled: the peak acceleration is the binding limit here, the peak speed stays within v.
  double peak_v = 0, peak_a = 0;
  for (int i = 0; i <= 2000; ++i) {
    const double s = T * i / 2000;
    double vel = 0, acc = 0;
    for (int k = 1; k < 6; ++k) vel += k * x[k].get<double>() * std::pow(s, k - 1);
    for (int k = 2; k < 6; ++k) acc += k * (k - 1) * x[k].get<double>() * std::pow(s, k - 2);
    peak_v = std::max(peak_v, std::abs(vel));
    peak_a = std::max(peak_a, std::abs(acc));
  }
  EXPECT_LE(peak_v, v + 1e-9);
  EXPECT_NEAR(peak_a, a, 1e-3 * a);
  for (int k = 1; k < 3; ++k) {  // y and z stay at 0.5
    const json& row = piece["coefficients"][k];
    EXPECT_NEAR(row[0].get<double>(), 0.5, 1e-12);
    for (size_t i = 1; i < row.size(); ++i) EXPECT_EQ(row[i].get<double>(), 0.0);
  }
}

}  // namespace
