#include "mpbench/map/environment.hpp"

#include <gtest/gtest.h>

#include "mpbench/map/ecs.hpp"

namespace mpb {
namespace {

TEST(Environment, StoredVoxelsAtTheirOwnResolutionAreUnchanged) {
  const VoxelMap map = generate_environment("obstacle", {}, 3)->rasterize(0.1);
  const Environment env = environment_from_voxels(map);
  EXPECT_EQ(env.origin, map.origin());
  EXPECT_EQ(env.record.kind, "obstacle");
  const VoxelMap same = env.rasterize(0.1);
  EXPECT_EQ(same.occupancy(), map.occupancy());
  EXPECT_EQ(same.record.seed, map.record.seed);
}

TEST(Environment, ResamplingKeepsThinWallsAndWholeBlocks) {
  // A 0.1 m thick wall at x in [1.0, 1.1) on a 0.1 m grid: at 0.2 m no coarse centre lies in it,
  // but the coarse cell [1.0, 1.2) contains the fine centres, so the wall survives.
  VoxelMap fine(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(20, 10, 10));
  for (int y = 0; y < 10; ++y)
    for (int z = 0; z < 10; ++z) fine.set_occupied(Eigen::Vector3i(10, y, z));
  const VoxelMap coarse = environment_from_voxels(fine).rasterize(0.2);
  EXPECT_EQ(coarse.dims(), Eigen::Vector3i(10, 5, 5));
  EXPECT_EQ(coarse.occupied_count(), 25u);
  for (int y = 0; y < 5; ++y) EXPECT_TRUE(coarse.occupied(Eigen::Vector3i(5, y, 2)));
  // Refining: every fine cell whose centre lies in an occupied coarse cell is occupied.
  const VoxelMap refined = environment_from_voxels(coarse).rasterize(0.1);
  EXPECT_EQ(refined.dims(), Eigen::Vector3i(20, 10, 10));
  EXPECT_EQ(refined.occupied_count(), 2u * 100);
  EXPECT_TRUE(refined.occupied(Eigen::Vector3i(10, 3, 3)));
  EXPECT_TRUE(refined.occupied(Eigen::Vector3i(11, 3, 3)));
}

TEST(Environment, StoredGeneratedMapsRegenerateTheirScene) {
  const VoxelMap planning = generate_environment("maze", {{"p", 0.2}}, 6)->rasterize(0.1);
  auto env = environment_for_map(planning);
  ASSERT_TRUE(env.ok()) << env.error().message;
  ASSERT_TRUE(std::holds_alternative<Scene>(env->source));
  const Ecs from_scene = compute_ecs(env->rasterize(0.2));
  const Ecs direct = compute_ecs(generate_environment("maze", {{"p", 0.2}}, 6)->rasterize(0.2));
  EXPECT_EQ(from_scene.occupied, direct.occupied);
  EXPECT_EQ(from_scene.clutter, direct.clutter);
  // A record that disagrees with the grid is refused rather than silently used.
  VoxelMap wrong = planning;
  wrong.record.params["size_x"] = 30.0;
  EXPECT_FALSE(environment_for_map(wrong).ok());
  // Maps without a generator record fall back to their voxels.
  VoxelMap hand(Eigen::Vector3d::Zero(), 0.2, Eigen::Vector3i(3, 3, 3));
  auto fallback = environment_for_map(hand);
  ASSERT_TRUE(fallback.ok());
  EXPECT_TRUE(std::holds_alternative<VoxelMap>(fallback->source));
}

TEST(Environment, GeneratorParamsListsTheKinds) {
  for (const auto& kind : generator_kinds()) {
    auto specs = generator_params(kind);
    ASSERT_TRUE(specs.ok()) << kind;
    for (const auto& s : *specs) {
      EXPECT_FALSE(s.help.empty()) << kind << "." << s.name;
      EXPECT_LE(s.min, s.default_value) << kind << "." << s.name;
      EXPECT_LE(s.default_value, s.max) << kind << "." << s.name;
    }
  }
  EXPECT_FALSE(generator_params("real").ok());
}

}  // namespace
}  // namespace mpb
