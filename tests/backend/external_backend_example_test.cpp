// The worked back-end example (examples/python_backend) end to end: `mpbench run --planners FILE`
// on a small experiment with JPS paths, beside GCOPTER on the same paths; every answer within the
// protocol, every trajectory checked and flown in the simulator like a built-in back-end's.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/temp_dir.hpp"

namespace {

using json = nlohmann::json;

TEST(ExternalBackEndExample, TheTrapezoidTrackerFliesBesideGcopter) {
  mpb::testing_support::TempDir dir;
  const std::string examples = std::string(MPBENCH_SOURCE_DIR) + "/examples";
  json planners;
  std::ifstream(examples + "/planners.json") >> planners;
  json mine = {{"planners", json::array()}};
  for (auto& p : planners["planners"])
    if (p["name"] == "example_python_trapezoid") {
      p["directory"] = examples;
      mine["planners"].push_back(p);
    }
  ASSERT_EQ(mine["planners"].size(), 1u);
  std::ofstream(dir.file("planners.json")) << mine;
  // An iteration budget: the paths do not depend on the machine's load.
  const json spec = {{"name", "example-backend"},
                     {"seed", 5},
                     {"maps", {{{"kind", "obstacle"}, {"count", 2}}}},
                     {"problems_per_map", 2},
                     {"frontends", {"jps"}},
                     {"backends", {"example_python_trapezoid", "gcopter"}},
                     {"budget_iters", 2000000},
                     {"threads", 2}};
  std::ofstream(dir.file("spec.json")) << spec;
  const std::string cmd = std::string(MPBENCH_BINARY) + " run " + dir.file("spec.json") +
                          " --planners " + dir.file("planners.json") + " --quiet --out " +
                          dir.file("out.jsonl") + " 2>" + dir.file("err.txt");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(dir.file("out.jsonl"));
  std::map<std::string, int> trials, optimised, flown;
  std::string line;
  const double v_max = 3.0;  // the default robot
  while (std::getline(in, line)) {
    const json t = json::parse(line);
    const std::string be = t["backend"];
    ++trials[be];
    if (t["frontend_success"] != true) continue;
    if (be == "gcopter") {
      EXPECT_TRUE(t["backend_roundtrip_ms"].is_null());
      continue;
    }
    // Every answer was in the protocol and a valid trajectory: the example always solves.
    EXPECT_TRUE(t["backend_roundtrip_ms"].is_number()) << line;
    EXPECT_EQ(t["backend_success"], true) << t["backend_reason"];
    if (t["backend_success"] != true) continue;
    ++optimised[be];
    EXPECT_GE(t["backend_roundtrip_ms"].get<double>(), t["backend_ms"].get<double>()) << line;
    // The tracker cruises at 0.8 v_max: never faster, and never sooner than the straight line
    // to the goal region at full speed.
    EXPECT_LE(t["max_speed"].get<double>(), 0.8 * v_max + 1e-6) << line;
    double crow = 0;
    for (int k = 0; k < 3; ++k)
      crow += std::pow(t["goal"][k].get<double>() - t["start"][k].get<double>(), 2);
    crow = std::sqrt(crow) - t["goal_threshold"].get<double>();
    EXPECT_GE(t["duration_s"].get<double>(), crow / v_max) << line;
    EXPECT_TRUE(t["tracking_error_m"].is_number()) << "the simulator flew it: " << line;
    if (t["success"] == true) ++flown[be];
  }
  EXPECT_EQ(trials["example_python_trapezoid"], 4);
  EXPECT_EQ(trials["gcopter"], 4);
  EXPECT_GE(optimised["example_python_trapezoid"], 1);
  EXPECT_GE(flown["example_python_trapezoid"], 1);
}

}  // namespace
