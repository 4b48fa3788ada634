#include "mpbench/map/obstacle.hpp"

#include <gtest/gtest.h>

#include "mpbench/map/ecs.hpp"

namespace mpb {
namespace {

TEST(Obstacle, DrawnParametersAreRecordedAndReproduceTheMap) {
  auto a = generate_environment("obstacle", nlohmann::json::object(), 21);
  ASSERT_TRUE(a.ok()) << a.error().message;
  const double fraction = a->record.params["fraction"].get<double>();
  EXPECT_GE(fraction, 0.0);
  EXPECT_LE(fraction, 0.25);
  auto b = generate_environment("obstacle", a->record.params, 21);
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(a->record.params, b->record.params);
  EXPECT_EQ(a->rasterize(0.1).occupancy(), b->rasterize(0.1).occupancy());
  // Another seed draws another fraction and map.
  auto c = generate_environment("obstacle", nlohmann::json::object(), 22);
  EXPECT_NE(c->record.params["fraction"], a->record.params["fraction"]);
  // Giving one parameter keeps the others' draws and the placement stream.
  auto d = generate_environment("obstacle", {{"scale", 0.4}}, 21);
  EXPECT_EQ(d->rasterize(0.2).occupancy(), a->rasterize(0.2).occupancy());
}

TEST(Obstacle, DensityFollowsTheTargetFraction) {
  for (double fraction : {0.0, 0.05, 0.15, 0.25}) {
    for (uint64_t seed = 1; seed <= 3; ++seed) {
      auto env = generate_environment("obstacle", {{"fraction", fraction}}, seed);
      ASSERT_TRUE(env.ok());
      const Ecs e = compute_ecs(env->rasterize(0.2));
      // Placement stops as soon as each kind's share is reached, so the density overshoots by
      // at most the last shape of each kind.
      EXPECT_GE(e.density, fraction) << "seed " << seed;
      EXPECT_LE(e.density, fraction + 0.05) << "seed " << seed;
    }
  }
}

TEST(Obstacle, OnlyTheRequestedKinds) {
  auto env = generate_environment("obstacle",
                                  {{"fraction", 0.1},
                                   {"share_cylinder", 1.0},
                                   {"share_ellipsoid", 0.0},
                                   {"share_polytope", 0.0},
                                   {"share_ring", 0.0},
                                   {"share_gate", 0.0}},
                                  3);
  ASSERT_TRUE(env.ok());
  const auto& scene = std::get<Scene>(env->source);
  ASSERT_FALSE(scene.primitives.empty());
  for (const auto& p : scene.primitives) EXPECT_TRUE(std::holds_alternative<Cylinder>(p));
}

TEST(Obstacle, FloorAndCeilingAndBadParameters) {
  auto env = generate_environment("obstacle", {{"fraction", 0.0}, {"floor", 1}, {"ceiling", 1}}, 1);
  ASSERT_TRUE(env.ok());
  const VoxelMap m = env->rasterize(0.2);
  EXPECT_EQ(m.occupied_count(), 2u * 100 * 50);  // one 0.2 m layer at the bottom and the top
  EXPECT_FALSE(generate_environment("obstacle", {{"fraction", -0.1}}, 1).ok());
  EXPECT_FALSE(generate_environment("obstacle", {{"size_z", -5}}, 1).ok());
  EXPECT_FALSE(generate_environment("obstacle", {{"gates", 3}}, 1).ok());
  EXPECT_FALSE(
      generate_environment("obstacle", {{"height_min", 0.9}, {"height_max", 0.5}}, 1).ok());
  auto zero = generate_environment("obstacle",
                                   {{"fraction", 0.1},
                                    {"share_cylinder", 0.0},
                                    {"share_ellipsoid", 0.0},
                                    {"share_polytope", 0.0},
                                    {"share_ring", 0.0},
                                    {"share_gate", 0.0}},
                                   1);
  ASSERT_FALSE(zero.ok());
  EXPECT_NE(zero.error().message.find("share"), std::string::npos);
}

}  // namespace
}  // namespace mpb
