#include "mpbench/experiment/runner.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "mpbench/backend/registry.hpp"
#include "mpbench/experiment/trial_record.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

// Small maps and iteration budgets: every planner is deterministic for its seed.
json small_spec() {
  json backends = json::array();
  for (const auto& b : backend_names()) backends.push_back(b);
  return {{"name", "determinism"},
          {"seed", 11},
          {"maps",
           {{{"kind", "maze"},
             {"count", 2},
             {"params", {{"size_x", 8}, {"size_y", 6}, {"size_z", 2}, {"p", {0.2, 0.6}}}}},
            {{"kind", "obstacle"},
             {"count", 2},
             {"params", {{"size_x", 10}, {"size_y", 6}, {"size_z", 3}}}}}},
          {"problems_per_map", 1},
          {"min_problem_distance", 4.0},
          {"frontends", {"jps", "rrtstar"}},
          {"backends", backends},
          {"budget_iters", 400}};
}

std::vector<json> run_lines(const ExperimentSpec& spec, int threads, Shard shard = {}) {
  std::vector<json> lines;
  RunOptions options;
  options.threads = threads;
  options.shard = shard;
  run_experiment(spec, options, [&](const TrialResult& r) { lines.push_back(to_json(r.record)); });
  return lines;
}

json without_timing(json line) {
  for (const auto& f : timing_fields()) line.erase(f);
  return line;
}

class RunnerTest : public testing::Test {
 protected:
  void SetUp() override {
    if (backend_names().empty()) GTEST_SKIP() << "no back-end registered";
    auto parsed = parse_experiment_spec(small_spec());
    ASSERT_TRUE(parsed.ok()) << parsed.error().message;
    spec_ = *parsed;
  }
  ExperimentSpec spec_;
};

TEST_F(RunnerTest, SameLinesWhateverTheThreadCount) {
  const auto one = run_lines(spec_, 1), two = run_lines(spec_, 2);
  ASSERT_EQ(one.size(), static_cast<size_t>(spec_.trial_count()));
  ASSERT_EQ(one.size(), two.size());
  for (size_t i = 0; i < one.size(); ++i)
    EXPECT_EQ(without_timing(one[i]).dump(), without_timing(two[i]).dump()) << "line " << i;
  // The lines are real trials: at least the grid front-end solved some problems.
  size_t solved = 0;
  for (const auto& l : one) solved += l["frontend_success"] == true;
  EXPECT_GT(solved, 0u);
}

TEST_F(RunnerTest, ShardsAreDisjointAndTheirUnionIsTheWhole) {
  const auto full = run_lines(spec_, 2);
  std::multiset<std::string> from_shards;
  std::set<std::pair<int, int>> keys;
  for (int k = 1; k <= 3; ++k)
    for (const auto& l : run_lines(spec_, 1, Shard{k, 3})) {
      from_shards.insert(without_timing(l).dump());
      EXPECT_TRUE(keys.insert({l["task_index"].get<int>(), l["backend_index"].get<int>()}).second)
          << "duplicate trial";
    }
  std::multiset<std::string> whole;
  for (const auto& l : full) whole.insert(without_timing(l).dump());
  EXPECT_EQ(from_shards, whole);
}

TEST_F(RunnerTest, StopFlagEndsTheRunWithFinishedTasksDelivered) {
  std::atomic<bool> stop{true};
  RunOptions options;
  options.threads = 1;
  options.stop = &stop;
  size_t got = 0;
  EXPECT_EQ(run_experiment(spec_, options, [&](const TrialResult&) { ++got; }), got);
  EXPECT_EQ(got, 0u);
}

// The pipeline fills the whole record: on a successful trial only the budget kind not given and
// the external planners' round trip (built-in front-ends have none) are null. A field added to
// the table but never set by run_trial fails here.
TEST_F(RunnerTest, ASuccessfulTrialFillsEveryField) {
  size_t successes = 0;
  for (const auto& line : run_lines(spec_, 2)) {
    if (line["success"] != true) continue;
    ++successes;
    for (const auto& f : trial_fields()) {
      if (f.name == "budget_ms") continue;
      if (f.name == "frontend_roundtrip_ms" || f.name == "backend_roundtrip_ms") {
        EXPECT_TRUE(line[std::string(f.name)].is_null())
            << "a built-in planner has no round trip";
        continue;
      }
      EXPECT_FALSE(line[std::string(f.name)].is_null()) << f.name << " is null";
    }
    EXPECT_TRUE(line["frontend_params"].is_object());
    EXPECT_FALSE(line["frontend_params"].empty()) << "resolved parameters include the defaults";
    EXPECT_EQ(line["budget_iters"], 400);
  }
  EXPECT_GT(successes, 0u);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// `mpbench plan` and the runner run the same pipeline: the runner's line for a problem of a
// stored map, replayed with plan's --start, --goal and --seed, is the same record (apart from
// wall-clock timings), success test included.
TEST(PlanCli, GivesTheRunnersRecordForTheSameProblem) {
  // A directory of this process's own: worktrees run the same test at the same time.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mpbench_plan_vs_run_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto map_path = dir / "obstacle.mpmap";
  const std::string bin = MPBENCH_BINARY;
  ASSERT_EQ(std::system((bin +
                         " map gen --kind obstacle --seed 5 --param size_x=12 "
                         "--param size_y=8 --param size_z=3 --out " +
                         map_path.string() + " > /dev/null")
                            .c_str()),
            0);
  for (const char* frontend : {"jps", "rrtstar"}) {
    auto spec =
        parse_experiment_spec({{"name", "plan"},
                               {"seed", 3},
                               {"maps", {{{"kind", "file"}, {"files", {map_path.string()}}}}},
                               {"min_problem_distance", 4.0},
                               {"frontends", {frontend}},
                               {"backends", {"gcopter"}},
                               {"budget_iters", 3000}});
    ASSERT_TRUE(spec.ok()) << spec.error().message;
    const auto lines = run_lines(*spec, 1);
    ASSERT_EQ(lines.size(), 1u);
    const json& line = lines[0];
    ASSERT_TRUE(line["start"].is_array()) << line["failure_reason"];
    // The start and goal exactly (17 significant digits read back as the same doubles).
    char start[128], goal[128];
    std::snprintf(start, sizeof start, "%.17g,%.17g,%.17g", line["start"][0].get<double>(),
                  line["start"][1].get<double>(), line["start"][2].get<double>());
    std::snprintf(goal, sizeof goal, "%.17g,%.17g,%.17g", line["goal"][0].get<double>(),
                  line["goal"][1].get<double>(), line["goal"][2].get<double>());
    const auto out = dir / "plan.json";
    const std::string cmd = bin + " plan --map " + map_path.string() + " --frontend " + frontend +
                            " --backend gcopter --start " + start + " --goal " + goal + " --seed " +
                            std::to_string(line["seed"].get<int64_t>()) +
                            " --budget-iters 3000 --json > " + out.string();
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    json planned = json::parse(slurp(out));
    planned.erase("artifacts");
    EXPECT_EQ(without_timing(planned).dump(2), without_timing(line).dump(2)) << frontend;
  }
  std::filesystem::remove_all(dir);
}

// The CLI: a bad spec exits non-zero with a message naming the key and writes nothing.
TEST(RunCli, BadSpecExitsNonZeroAndWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("mpbench_run_cli_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto spec_path = dir / "bad.json", out = dir / "out.jsonl", err = dir / "err.txt";
  std::filesystem::remove(out);
  std::ofstream(spec_path) << R"({"name":"x","maps":[{"kind":"maze","count":1}],)"
                              R"("frontends":["jps"],"backends":["gcopter"],"problemz":1})";
  const std::string cmd = std::string(MPBENCH_BINARY) + " run " + spec_path.string() + " --out " +
                          out.string() + " 2> " + err.string();
  EXPECT_NE(std::system(cmd.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(out));
  std::ifstream in(err);
  std::string message((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("'problemz'"), std::string::npos) << message;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace mpb
