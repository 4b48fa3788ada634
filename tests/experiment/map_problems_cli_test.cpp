// `mpbench map problems` prints the problems the trials fly, and `mpbench frontend` plans on the
// map the trials plan on (issue 11): run as a user would, on maps saved as files.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

class MapProblemsCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("mpbench_map_problems_cli_" + std::to_string(::getpid()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // The problems the CLI prints for `args`, as [[start], [goal]] pairs; fails on a non-zero exit.
  json cli_problems(const std::string& args) const {
    const std::string cmd = std::string(MPBENCH_BINARY) + " map problems " + args + " >" +
                            path("out.txt") + " 2>" + path("err.txt");
    const int raw = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << cmd;
    std::ifstream f(path("out.txt"));
    std::stringstream ss;
    ss << f.rdbuf();
    return json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
  }

  static json as_json(const std::vector<Problem>& problems) {
    json out = json::array();
    for (const Problem& p : problems)
      out.push_back({{"start", {p.start.x(), p.start.y(), p.start.z()}},
                     {"goal", {p.goal.x(), p.goal.y(), p.goal.z()}}});
    return out;
  }

  fs::path dir_;
};

ExperimentSpec problems_spec(double radius) {
  auto spec = parse_experiment_spec(
      {{"name", "map-problems-cli"},
       {"seed", 23},
       {"maps",
        {{{"kind", "maze"},
          {"count", 2},
          {"params", {{"size_x", 10}, {"size_y", 8}, {"size_z", 3}, {"p", {0.2, 0.6}}}}},
         {{"kind", "obstacle"}, {"count", 2}, {"params", {{"size_x", 20}, {"size_y", 10}}}}}},
       {"problems_per_map", 5},
       {"min_problem_distance", 6.0},
       {"robot", {{"radius", radius}}},
       {"frontends", {"jps"}},
       {"backends", {"gcopter"}}});
  EXPECT_TRUE(spec.ok()) << spec.error().message;
  return *spec;
}

// Every map of the spec, saved as the runner made it: the CLI, given the spec's settings and
// nothing else (the seed is the file's), prints exactly the runner's problems, the maze's fixed
// problem first. The sampler without the body (what the command used before) differs.
TEST_F(MapProblemsCli, PrintsTheProblemsTheTrialsFly) {
  for (double radius : {0.2, 0.25}) {
    const ExperimentSpec spec = problems_spec(radius);
    for (int i = 0; i < spec.map_count(); ++i) {
      auto map = prepare_map(spec, i);
      ASSERT_TRUE(map.ok()) << map.error().message;
      ASSERT_FALSE(map->problems.empty()) << "map " << i;
      ASSERT_EQ(map->planning.record.seed, map_seed(spec, i));
      const std::string file = path("map" + std::to_string(i) + ".mpmap");
      ASSERT_TRUE(save_mpmap(map->planning, file).ok());
      const json got =
          cli_problems(file + " --count 5 --min-distance 6 --radius " + std::to_string(radius));
      EXPECT_EQ(got, as_json(map->problems)) << "map " << i << ", radius " << radius;
      EXPECT_NE(got, as_json(sample_problems(map->planning.inflated(spec.inflation), map->record, 5,
                                             map_seed(spec, i), 6.0)))
          << "map " << i;
    }
  }
}

// A map file run under another spec (kind "file") takes its seed from the run, not from the file:
// --seed gives it.
TEST_F(MapProblemsCli, SeedIsTheMapSeedOfTheTrials) {
  const ExperimentSpec generated = problems_spec(0.2);
  auto made = prepare_map(generated, 2);
  ASSERT_TRUE(made.ok()) << made.error().message;
  const std::string file = path("obstacle.mpmap");
  ASSERT_TRUE(save_mpmap(made->planning, file).ok());
  ExperimentSpec spec = generated;
  spec.seed = 99;
  spec.maps = {MapSetSpec{"file", 1, json::object(), {file}, {}, {}}};
  auto run = prepare_map(spec, 0);
  ASSERT_TRUE(run.ok()) << run.error().message;
  ASSERT_NE(map_seed(spec, 0), made->planning.record.seed);
  const json got = cli_problems(file + " --count 5 --min-distance 6 --seed " +
                                std::to_string(map_seed(spec, 0)));
  EXPECT_EQ(got, as_json(run->problems));
  EXPECT_NE(got, cli_problems(file + " --count 5 --min-distance 6"));
}

// `mpbench frontend` plans on the trials' map: the floor is an obstacle inflated like the others
// (trial_inflated_map), so a start closer to it than the inflation is in collision, as in a trial;
// with --inflate 0 the floor rule goes with the inflation. Before, the command inflated only the
// occupied cells and planned from 0.2 m above the floor.
TEST_F(MapProblemsCli, FrontendPlansOnTheTrialsMap) {
  const VoxelMap empty(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(100, 60, 30));
  const std::string file = path("empty.mpmap");
  ASSERT_TRUE(save_mpmap(empty, file).ok());
  const auto frontend = [&](const std::string& args, json* out) {
    const std::string cmd = std::string(MPBENCH_BINARY) + " frontend --map " + file +
                            " --planner jps --goal 8,4,1.5 --json " + args + " >" +
                            path("out.txt") + " 2>" + path("err.txt");
    const int raw = std::system(cmd.c_str());
    std::ifstream f(path("out.txt"));
    std::stringstream ss;
    ss << f.rdbuf();
    *out = json::parse(ss.str(), nullptr, /*allow_exceptions=*/false);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  };
  json low;
  EXPECT_EQ(frontend("--start 1,1,0.2", &low), 1);
  EXPECT_EQ(low.value("status", ""), "start_in_collision") << low.dump();
  json uninflated;
  EXPECT_EQ(frontend("--start 1,1,0.2 --inflate 0", &uninflated), 0);
  EXPECT_EQ(uninflated.value("success", false), true) << uninflated.dump();
  json high;
  ASSERT_EQ(frontend("--start 1,1,0.5", &high), 0);
  ASSERT_EQ(high.value("success", false), true) << high.dump();
  ASSERT_FALSE(high["path"].empty());
  for (const auto& p : high["path"]) EXPECT_GE(p[2].get<double>(), 0.3) << high["path"].dump();
}

}  // namespace
}  // namespace mpb
