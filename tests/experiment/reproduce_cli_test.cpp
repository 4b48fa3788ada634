// `mpbench reproduce` and `mpbench map crops|import` on real scans, run as a user would.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mpbench/map/mpmap_io.hpp"

namespace mpb {
namespace {

namespace fs = std::filesystem;

std::string scan(const std::string& name) {
  const char* env = std::getenv("MPBENCH_SCANS_DIR");
  const std::string path = std::string(env && *env ? env : "/var/cache/mpbench/scans") + "/" + name;
  if (!fs::is_regular_file(path))
    ADD_FAILURE() << path << " is missing: run scripts/fetch_scans.sh";
  return path;
}

class RealCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("mpbench_real_cli_" + std::to_string(::getpid()) + "_" +
                                     testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  struct Run {
    int status = -1;
    std::string out, err;
  };
  Run run(const std::string& args) const {
    const std::string cmd =
        std::string(MPBENCH_BINARY) + " " + args + " >" + path("out.txt") + " 2>" + path("err.txt");
    const int raw = std::system(cmd.c_str());
    return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, slurp(path("out.txt")), slurp(path("err.txt"))};
  }
  static std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
  fs::path dir_;
};

TEST_F(RealCli, CropsOfARealScanAreFilesWithTheirRecord) {
  const std::string out = path("crops");
  auto r = run("map crops " + scan("urban.las") +
               " --count 3 --seed 9 --yaw --min-density 0.001 --out-dir " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  auto index = nlohmann::json::parse(slurp(out + "/crops.json"));
  ASSERT_EQ(index["crops"].size(), 3u);
  EXPECT_EQ(index["source"], "urban.las");
  for (const auto& c : index["crops"]) {
    auto map = load_mpmap(out + "/" + c["file"].get<std::string>());
    ASSERT_TRUE(map.ok()) << map.error().message;
    EXPECT_EQ(map->record.kind, "real");
    EXPECT_EQ(map->record.params["crop"], c["crop"]);
    EXPECT_GE(c["ecs"]["density"].get<double>(), 0.001);
  }
  // Same seed, same crops.
  auto again = run("map crops " + scan("urban.las") +
                   " --count 3 --seed 9 --yaw --min-density 0.001 --out-dir " + path("again"));
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_EQ(slurp(out + "/crops.json"), slurp(path("again") + "/crops.json"));
  EXPECT_EQ(slurp(out + "/crop-002.mpmap"), slurp(path("again") + "/crop-002.mpmap"));
}

TEST_F(RealCli, ImportReadsLasAndOctomapAndRefusesLaz) {
  // 0.2 m: at 0.1 m the tile is 919 x 700 x 319 cells, above the CLI's max_grid_cells (issue 14).
  auto las = run("map import " + scan("urban.las") + " --drop-class 2 --resolution 0.2 --out " +
                 path("u.mpmap"));
  ASSERT_EQ(las.status, 0) << las.err;
  auto map = load_mpmap(path("u.mpmap"));
  ASSERT_TRUE(map.ok());
  EXPECT_GT(map->record.params["dropped_points"].get<int>(), 0);
  auto bt = run("map import " + scan("geb079.bt") + " --resolution 0.2 --out " + path("g.mpmap"));
  ASSERT_EQ(bt.status, 0) << bt.err;
  EXPECT_NE(bt.out.find("occupied octree leaves"), std::string::npos);
  std::ofstream(path("tile.laz")) << "LASF";
  auto laz = run("map import " + path("tile.laz") + " --out " + path("t.mpmap"));
  EXPECT_EQ(laz.status, 1);
  EXPECT_NE(laz.err.find("tile.laz"), std::string::npos);
  EXPECT_FALSE(fs::exists(path("t.mpmap")));
  auto filter_on_ply =
      run("map import " + scan("b9_training.ply") + " --drop-class 2 --out " + path("b.mpmap"));
  EXPECT_EQ(filter_on_ply.status, 1);
  EXPECT_NE(filter_on_ply.err.find("LAS files only"), std::string::npos);
}

// A reduced quick run (one map per kind, real crops of urban.las among them): the report holds
// every cell of the paper's Table I beside ours, with intervals and marks.
TEST_F(RealCli, ReproduceWritesTheReportBesideThePaper) {
  const std::string out = path("repro");
  auto r = run("reproduce --scale quick --maps 1 --threads 2 --real " + scan("urban.las") +
               " --real-min-density 0.001 --out-dir " + out);
  ASSERT_EQ(r.status, 0) << r.err;
  const auto report = nlohmann::json::parse(slurp(out + "/report.json"));
  EXPECT_EQ(report["scale"], "quick");
  EXPECT_EQ(report["trials"], 3 * 5 * 2);  // 3 maps x 5 front-ends x 2 back-ends
  EXPECT_GE(report["wall_time_s"].get<double>(), 0.0);
  const auto& comparison = report["comparison"];
  EXPECT_EQ(comparison["success"].size(), 15u);
  const auto& marks = comparison["marks"];
  EXPECT_EQ(marks["below"].get<int>() + marks["consistent"].get<int>() + marks["above"].get<int>() +
                marks["no_data"].get<int>(),
            45);
  EXPECT_EQ(marks["no_data"], 0);  // all three map kinds ran
  for (const auto& row : comparison["success"])
    for (const auto& cell : row["cells"]) {
      EXPECT_EQ(cell["trials"], 1);
      EXPECT_LE(cell["lower"].get<double>(), cell["ours"].get<double>());
      EXPECT_GE(cell["upper"].get<double>(), cell["ours"].get<double>());
    }
  const std::string md = slurp(out + "/report.md");
  EXPECT_NE(md.find("Table I"), std::string::npos);
  EXPECT_NE(md.find("| real | jps |"), std::string::npos);
  EXPECT_NE(md.find("Design and Evaluation of Motion Planners"), std::string::npos);
  EXPECT_EQ(md, r.out);
  // Every trial line is kept beside the report.
  std::ifstream lines(out + "/results.jsonl");
  int n = 0;
  for (std::string line; std::getline(lines, line);) ++n;
  EXPECT_EQ(n, 30);
}

}  // namespace
}  // namespace mpb
