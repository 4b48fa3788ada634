// Both worked examples (examples/python_frontend, examples/cpp_frontend) end to end: `mpbench run
// --planners FILE` on a small experiment beside JPS, every trial answered within the protocol, the
// paths checked by mpbench and flown through the back-end like a built-in planner's.
#include <cstdlib>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "db/temp_dir.hpp"

namespace {

using json = nlohmann::json;

TEST(ExternalExamples, BothRunAnExperimentBesideJps) {
  mpb::testing_support::TempDir dir;
  const std::string examples = std::string(MPBENCH_SOURCE_DIR) + "/examples";
  json planners;
  std::ifstream(examples + "/planners.json") >> planners;
  // The shipped file, with the C++ example where this build put it.
  for (auto& p : planners["planners"]) {
    p["directory"] = examples;
    if (p["name"] == "example_cpp_astar") p["command"] = {MPBENCH_EXAMPLE_CPP};
  }
  std::ofstream(dir.file("planners.json")) << planners;
  // An iteration budget: the outcome does not depend on the machine's load.
  const json spec = {{"name", "examples"},
                     {"seed", 5},
                     {"maps", {{{"kind", "obstacle"}, {"count", 2}}}},
                     {"problems_per_map", 2},
                     {"frontends", {"example_python_rrt", "example_cpp_astar", "jps"}},
                     {"backends", {"gcopter"}},
                     {"simulate", false},
                     {"budget_iters", 2000000},
                     {"threads", 2}};
  std::ofstream(dir.file("spec.json")) << spec;
  const std::string cmd = std::string(MPBENCH_BINARY) + " run " + dir.file("spec.json") +
                          " --planners " + dir.file("planners.json") + " --quiet --out " +
                          dir.file("out.jsonl") + " 2>" + dir.file("err.txt");
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(dir.file("out.jsonl"));
  std::map<std::string, int> trials, solved;
  std::string line;
  while (std::getline(in, line)) {
    const json t = json::parse(line);
    const std::string fe = t["frontend"];
    ++trials[fe];
    if (t["frontend_success"] == true) ++solved[fe];
    if (fe == "jps") {
      EXPECT_TRUE(t["frontend_roundtrip_ms"].is_null());
      continue;
    }
    // Every external answer was in the protocol: no crash, timeout or protocol_error.
    EXPECT_TRUE(t["frontend_roundtrip_ms"].is_number()) << line;
    const std::string reason = t["frontend_reason"];
    EXPECT_TRUE(reason.empty() || reason.rfind("timeout", 0) == 0 ||
                reason.rfind("no_path", 0) == 0)
        << fe << ": " << reason;
    if (t["frontend_success"] == true) {
      EXPECT_GE(t["frontend_roundtrip_ms"].get<double>(), 0.0);
      EXPECT_GT(t["frontend_length_m"].get<double>(), 0.0);
    }
  }
  for (const char* fe : {"example_python_rrt", "example_cpp_astar", "jps"})
    EXPECT_EQ(trials[fe], 4) << fe;
  // A* on the voxels is complete: it solves every problem JPS solves.
  EXPECT_EQ(solved["example_cpp_astar"], solved["jps"]);
  EXPECT_GE(solved["example_python_rrt"], 1);
}

}  // namespace
