// The `mpbench map` subcommands, run as a user would: the built binary in a shell.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "mpbench/map/mpmap_io.hpp"

namespace mpb {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;
  std::string out, err;
};

class MapCli : public testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() / ("mpbench_map_cli_" + std::to_string(::getpid()) + "_" +
                                     testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  CliRun run(const std::string& args) const {
    const std::string out = path("stdout.txt"), err = path("stderr.txt");
    const std::string cmd = std::string(MPBENCH_BINARY) + " map " + args + " >" + out + " 2>" + err;
    const int raw = std::system(cmd.c_str());
    CliRun r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  static std::string slurp(const std::string& p) {
    std::ifstream f(p, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
  }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name), std::ios::binary) << text;
  }

  fs::path dir_;
};

TEST_F(MapCli, GenInfoEcsExportProblems) {
  const std::string map = path("maze.mpmap");
  CliRun gen = run("gen --kind maze --seed 4 --param p=0.2 --out " + map);
  ASSERT_EQ(gen.status, 0) << gen.err;
  ASSERT_TRUE(fs::exists(map));

  CliRun info = run("info " + map + " --json");
  ASSERT_EQ(info.status, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["dims"], nlohmann::json({200, 100, 50}));
  EXPECT_EQ(j["record"]["kind"], "maze");
  EXPECT_EQ(j["record"]["params"]["p"], 0.2);
  EXPECT_EQ(j["record"]["seed"], 4);

  CliRun ecs = run("ecs " + map + " --json");
  ASSERT_EQ(ecs.status, 0) << ecs.err;
  const auto e = nlohmann::json::parse(ecs.out);
  EXPECT_EQ(e["cells"], 125000);
  EXPECT_EQ(e["radius"], 0.2);
  for (const char* key : {"density", "clutter", "structure"}) {
    EXPECT_GT(e[key].get<double>(), 0) << key;
    EXPECT_LE(e[key].get<double>(), 1) << key;
  }

  const std::string pcd = path("maze.pcd");
  CliRun exported = run("export " + map + " --pcd " + pcd);
  ASSERT_EQ(exported.status, 0) << exported.err;
  CliRun imported =
      run("import " + pcd + " --crop 0,0,0,20,10,5 --resolution 0.1 --out " + path("back.mpmap"));
  ASSERT_EQ(imported.status, 0) << imported.err;
  EXPECT_EQ(load_mpmap(map)->occupancy(), load_mpmap(path("back.mpmap"))->occupancy());

  CliRun problems = run("problems " + map + " --count 3 --seed 2 --json");
  ASSERT_EQ(problems.status, 0) << problems.err;
  const auto p = nlohmann::json::parse(problems.out);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0]["start"], nlohmann::json({1.0, 1.0, 2.5}));  // the maze's fixed problem
  EXPECT_EQ(p[0]["goal"], nlohmann::json({19.0, 9.0, 2.5}));
}

TEST_F(MapCli, SameSeedSameFile) {
  ASSERT_EQ(run("gen --kind obstacle --seed 8 --out " + path("a.mpmap")).status, 0);
  ASSERT_EQ(run("gen --kind obstacle --seed 8 --out " + path("b.mpmap")).status, 0);
  EXPECT_EQ(slurp(path("a.mpmap")), slurp(path("b.mpmap")));
}

TEST_F(MapCli, BadInputFailsWithAMessageAndNoOutputFile) {
  write("garbage.mpmap", "definitely not a map");
  write("garbage.pcd", "# .PCD v0.7\nFIELDS x y z\nnonsense\n");
  write("empty.xyz", "# no points\n");
  write("cloud.xyz", "0 0 0\n1 1 1\n2 2 2\n");
  ASSERT_EQ(run("gen --kind maze --seed 1 --out " + path("good.mpmap")).status, 0);
  const std::string good = slurp(path("good.mpmap"));
  write("truncated.mpmap", good.substr(0, good.size() / 2));
  const std::string out = path("out.mpmap");
  const struct {
    std::string args, expect;
  } cases[] = {
      {"gen --kind castle --seed 1 --out " + out, "castle"},
      {"gen --kind maze --param pp=0.1 --out " + out, "'pp'"},
      {"gen --kind maze --param size_x=-20 --out " + out, "size_x"},
      {"gen --kind maze --param p=abc --out " + out, "'p' must be a number"},
      {"gen --kind maze --seed -3 --out " + out, "--seed"},
      {"gen --kind maze --bogus 1 --out " + out, "--bogus"},
      {"import " + path("garbage.pcd") + " --out " + out, "pcd"},
      {"import " + path("empty.xyz") + " --out " + out, "empty"},
      {"import " + path("cloud.xyz") + " --crop 10,10,10,11,11,11 --out " + out, "contains none"},
      {"import " + path("cloud.xyz") + " --crop 1,2,3 --out " + out, "--crop"},
      {"import " + path("missing.ply") + " --out " + out, "missing.ply"},
      {"ecs " + path("garbage.mpmap"), "magic"},
      {"ecs " + path("truncated.mpmap"), "truncated"},
      {"info " + path("missing.mpmap"), "missing.mpmap"},
      {"export " + path("truncated.mpmap") + " --pcd " + path("out.pcd"), "truncated"},
      {"problems " + path("good.mpmap"), "--count"},
      {"frobnicate", "frobnicate"},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_NE(r.status, 0) << c.args;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
    EXPECT_FALSE(fs::exists(path("out.pcd"))) << c.args;
  }
}

// Issue 14's items 3, 4, 8, 16 and 19 as a user meets them: refused with the limit named, exit
// status 1 (2 for a bad command line), no output file, and a small peak RSS in every child.
TEST_F(MapCli, HostileInputIsRefusedNamingTheLimit) {
  write("far.xyz", "0 0 0\n209715.2 209715.2 419430.4\n");  // item 4
  std::string sixty;  // item 16: a 60-point cloud with one coordinate at 4e5 m
  for (int i = 0; i < 59; ++i)
    sixty += std::to_string(i % 5) + " " + std::to_string(i / 5) + " 1\n";
  write("sixty.xyz", sixty + "400000 0 0\n");
  write("apart.xyz", "0 0 0\n1e12 1 1\n");  // item 16: used to collapse to 1 x 10 x 10
  {
    VoxelMap huge(Eigen::Vector3d::Zero(), 419430.4, Eigen::Vector3i(1, 1, 2));  // item 3
    huge.set_occupied(Eigen::Vector3i(0, 0, 0));
    ASSERT_TRUE(save_mpmap(huge, path("huge.mpmap")).ok());
    VoxelMap tiny(Eigen::Vector3d::Zero(), 1e-300, Eigen::Vector3i(2, 2, 2));  // item 8
    ASSERT_TRUE(save_mpmap(tiny, path("tiny.mpmap")).ok());
  }
  ASSERT_EQ(run("gen --kind maze --seed 1 --out " + path("good.mpmap")).status, 0);
  const std::string out = path("out.mpmap");
  const struct {
    std::string args, expect;
    int status;
  } cases[] = {
      {"import " + path("far.xyz") + " --out " + out, "max_grid_cells", 1},
      {"import " + path("sixty.xyz") + " --out " + out, "max_grid_cells", 1},
      {"import " + path("apart.xyz") + " --out " + out, "cells", 1},
      {"ecs " + path("huge.mpmap"), "max_resolution", 1},
      {"info " + path("huge.mpmap"), "max_resolution", 1},
      {"problems " + path("tiny.mpmap") + " --count 1", "min_resolution", 1},
      {"problems " + path("good.mpmap") + " --count 1000000000000", "max_problems_per_map", 1},
      {"problems " + path("good.mpmap") + " --count 1 --inflation 50", "max_inflation_cells", 1},
      {"ecs " + path("good.mpmap") + " --radius 0.001", "max_grid_cells", 1},
      {"gen --kind maze --resolution 0.0001 --out " + out, "min_resolution", 1},
      {"gen --kind maze --seed 9007199254740992 --out " + out, "--seed", 2},  // 2^53
      {"gen --kind maze --seed 0x10 --out " + out, "--seed", 2},
      {"gen --kind maze --resolution 0x1p-3 --out " + out, "--resolution", 2},
      {"gen --kind maze \"--resolution= 0.1\" --out " + out, "--resolution", 2},
      {"gen --kind maze --param p=0x0.8 --out " + out, "'p' must be a number", 1},
  };
  for (const auto& c : cases) {
    const CliRun r = run(c.args);
    EXPECT_EQ(r.status, c.status) << c.args << "\nstderr: " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.args << "\nstderr: " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.args;
  }
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  EXPECT_LT(children.ru_maxrss / 1024.0, 300.0)
      << "a child peaked at " << children.ru_maxrss << " KiB";
}

// Item 17 through the CLI: export then import without a crop gives the same map back.
TEST_F(MapCli, ExportImportRoundTripIsExactWithoutACrop) {
  ASSERT_EQ(run("gen --kind maze --seed 4 --out " + path("m.mpmap")).status, 0);
  ASSERT_EQ(run("export " + path("m.mpmap") + " --pcd " + path("m.pcd")).status, 0);
  const CliRun r = run("import " + path("m.pcd") + " --out " + path("r.mpmap"));
  ASSERT_EQ(r.status, 0) << r.err;
  auto original = load_mpmap(path("m.mpmap"));
  auto back = load_mpmap(path("r.mpmap"));
  ASSERT_TRUE(original.ok() && back.ok());
  EXPECT_EQ(back->dims(), original->dims());
  EXPECT_EQ(back->occupancy(), original->occupancy());
}

}  // namespace
}  // namespace mpb
