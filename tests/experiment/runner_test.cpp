#include "mpbench/experiment/runner.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "mpbench/backend/registry.hpp"
#include "mpbench/experiment/summary.hpp"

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
  run_experiment(spec, options, [&](const TrialResult& r) { lines.push_back(r.line); });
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

TEST_F(RunnerTest, SummaryCountsEveryTrialOnce) {
  const auto lines = run_lines(spec_, 2);
  const json summary = summarize_lines(lines);
  EXPECT_EQ(summary["trials"], lines.size());
  size_t runs = 0;
  for (const auto& row : summary["success"]) runs += row["runs"].get<size_t>();
  EXPECT_EQ(runs * spec_.backends.size(), lines.size());
}

// The CLI: a bad spec exits non-zero with a message naming the key and writes nothing.
TEST(RunCli, BadSpecExitsNonZeroAndWritesNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "mpbench_run_cli_test";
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
}

}  // namespace
}  // namespace mpb
