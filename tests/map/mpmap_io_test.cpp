#include "mpbench/map/mpmap_io.hpp"

#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mpbench/map/environment.hpp"
#include "mpbench/map/point_cloud.hpp"

namespace mpb {
namespace {

std::filesystem::path temp_dir() {
  return std::filesystem::temp_directory_path() /
         ("mpbench_map_test_" + std::to_string(::getpid()));
}

// Removes this process's temporary files after the last test.
class TempDirCleanup : public testing::Environment {
 public:
  void TearDown() override { std::filesystem::remove_all(temp_dir()); }
};
const auto* const kCleanup = testing::AddGlobalTestEnvironment(new TempDirCleanup);

std::string temp_path(const std::string& name) {
  const auto dir = temp_dir();
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

VoxelMap obstacle_map(uint64_t seed, double res = 0.1) {
  return generate_environment("obstacle", nlohmann::json::object(), seed)->rasterize(res);
}

TEST(Mpmap, SameSeedGivesByteIdenticalFiles) {
  for (const char* kind : {"maze", "obstacle"}) {
    const std::string a = encode_mpmap(generate_environment(kind, {}, 9)->rasterize(0.1));
    const std::string b = encode_mpmap(generate_environment(kind, {}, 9)->rasterize(0.1));
    const std::string c = encode_mpmap(generate_environment(kind, {}, 10)->rasterize(0.1));
    EXPECT_EQ(a, b) << kind;
    EXPECT_NE(a, c) << kind;
    const std::string pa = temp_path(std::string(kind) + "_a.mpmap");
    const std::string pb = temp_path(std::string(kind) + "_b.mpmap");
    ASSERT_TRUE(save_mpmap(generate_environment(kind, {}, 9)->rasterize(0.1), pa).ok());
    ASSERT_TRUE(save_mpmap(generate_environment(kind, {}, 9)->rasterize(0.1), pb).ok());
    EXPECT_EQ(read_file_bytes(pa).value(), read_file_bytes(pb).value());
  }
}

TEST(Mpmap, RoundTripKeepsGridAndRecord) {
  VoxelMap map = generate_environment("maze", {{"p", 0.25}}, 3)->rasterize(0.1);
  map.record.params["note"] = "hand-made extra key";
  const std::string path = temp_path("maze.mpmap");
  ASSERT_TRUE(save_mpmap(map, path).ok());
  auto back = load_mpmap(path);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->dims(), map.dims());
  EXPECT_EQ(back->origin(), map.origin());
  EXPECT_EQ(back->resolution(), map.resolution());
  EXPECT_EQ(back->occupancy(), map.occupancy());
  EXPECT_EQ(back->record.kind, "maze");
  EXPECT_EQ(back->record.seed, 3u);
  EXPECT_EQ(back->record.params, map.record.params);
  ASSERT_TRUE(back->record.fixed_problem.has_value());
  EXPECT_EQ(back->record.fixed_problem->start, map.record.fixed_problem->start);
  EXPECT_EQ(back->record.fixed_problem->goal, map.record.fixed_problem->goal);
  // Odd dims (not a multiple of 8 cells) and a non-zero origin.
  VoxelMap odd(Eigen::Vector3d(-1.25, 3.5, 0.125), 0.3, Eigen::Vector3i(3, 5, 7));
  for (size_t k = 0; k < odd.cell_count(); k += 3) odd.set_occupied(k);
  auto odd_back = decode_mpmap(encode_mpmap(odd));
  ASSERT_TRUE(odd_back.ok());
  EXPECT_EQ(odd_back->occupancy(), odd.occupancy());
  EXPECT_EQ(odd_back->origin(), odd.origin());
  EXPECT_FALSE(odd_back->record.fixed_problem.has_value());
}

TEST(Mpmap, TruncatedOrCorruptedInputIsAnErrorNotACrash) {
  const std::string bytes = encode_mpmap(obstacle_map(2, 0.2));
  for (size_t n = 0; n < bytes.size(); n += std::max<size_t>(1, bytes.size() / 97)) {
    auto r = decode_mpmap(std::string_view(bytes).substr(0, n));
    EXPECT_FALSE(r.ok()) << "truncated to " << n;
  }
  EXPECT_FALSE(decode_mpmap(bytes.substr(0, bytes.size() - 1)).ok());
  EXPECT_FALSE(decode_mpmap(bytes + "x").ok());
  for (size_t at : {size_t{3}, size_t{12}, size_t{30}, bytes.size() / 2, bytes.size() - 2}) {
    std::string bad = bytes;
    bad[at] = static_cast<char>(bad[at] ^ 0x5a);
    auto r = decode_mpmap(bad);
    ASSERT_FALSE(r.ok()) << "flipped byte " << at;
    EXPECT_FALSE(r.error().message.empty());
  }
  auto garbage = decode_mpmap("this is not a map at all, just some text");
  ASSERT_FALSE(garbage.ok());
  EXPECT_NE(garbage.error().message.find("magic"), std::string::npos);
  auto missing = load_mpmap(temp_path("does_not_exist.mpmap"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().code, "io");
}

TEST(Mpmap, FailedSaveLeavesNoFile) {
  const std::string path = temp_path("no_such_dir/x.mpmap");
  EXPECT_FALSE(save_mpmap(obstacle_map(1, 0.2), path).ok());
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(Pcd, ExportThenImportGivesTheSameGrid) {
  const VoxelMap map = obstacle_map(5, 0.2);
  ASSERT_GT(map.occupied_count(), 0u);
  const std::string path = temp_path("centres.pcd");
  ASSERT_TRUE(export_pcd(map, path).ok());
  const Eigen::AlignedBox3d box(map.origin(), map.max_corner());
  auto env = environment_from_cloud_file(path, box, 0.2);
  ASSERT_TRUE(env.ok()) << env.error().message;
  EXPECT_EQ(env->record.kind, "real");
  EXPECT_EQ(env->record.params["points"], map.occupied_count());
  const VoxelMap back = env->rasterize(0.2);
  EXPECT_EQ(back.dims(), map.dims());
  EXPECT_EQ(back.occupancy(), map.occupancy());
}

}  // namespace
}  // namespace mpb
