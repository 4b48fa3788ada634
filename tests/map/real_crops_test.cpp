#include "mpbench/map/real_crops.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "map/real_scans.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb {
namespace {

// urban.las is sparse (about 2 points per m^2 of ground), so its crops are thin: the density
// floor is lowered to what such a scan can give.
CropSetOptions urban_options(bool yaw) {
  CropSetOptions o;
  o.yaw = yaw;
  o.filter.min_density = 0.001;
  return o;
}

const Scan& urban() {
  static const Scan scan = [] {
    auto s = read_scan_file(test::real_scan("urban.las"));
    EXPECT_TRUE(s.ok()) << s.error().message;
    return s.ok() ? *s : Scan{};
  }();
  return scan;
}

std::vector<Eigen::Vector3d> corners(const CropPose& pose) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<Eigen::Vector3d> out;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d sign(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
    out.push_back(pose.centre + r * sign.cwiseProduct(pose.size / 2));
  }
  return out;
}

TEST(RealCrops, AYawedCropSeesTheScanInItsOwnFrame) {
  Scan scan;
  scan.name = "two.xyz";
  scan.geometry = PointSet{{{10.0, 20.0, 1.0}, {12.0, 20.0, 1.0}}};
  scan.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(40, 40, 5));
  // A 4 x 2.5 x 2 crop centred on (11, 20, 1) turned by 90 degrees: the crop's x axis is the
  // scan's y axis, so the two points 2 m apart along scan x lie along crop -y, at
  // y_crop = 1.25 + 1 and 1.25 - 1.
  CropPose pose;
  pose.centre = {11, 20, 1};
  pose.yaw = M_PI / 2;
  pose.size = {4, 2.5, 2};
  auto env = crop_environment(scan, pose);
  ASSERT_TRUE(env.ok()) << env.error().message;
  const auto& points = std::get<PointSet>(env->source).points;
  ASSERT_EQ(points.size(), 2u);
  EXPECT_TRUE(points[0].isApprox(Eigen::Vector3d(2, 2.25, 1), 1e-12)) << points[0].transpose();
  EXPECT_TRUE(points[1].isApprox(Eigen::Vector3d(2, 0.25, 1), 1e-12)) << points[1].transpose();
  EXPECT_EQ(env->origin, Eigen::Vector3d::Zero());
  EXPECT_EQ(env->size, pose.size);
}

TEST(RealCrops, SetsAreDeterministicAndInsideTheScan) {
  const Scan& scan = urban();
  ASSERT_FALSE(scan.name.empty());
  std::vector<CropPose> poses;
  for (uint64_t member = 0; member < 12; ++member) {
    SCOPED_TRACE(member);
    const uint64_t seed = derive_seed(42, member);
    auto a = pick_crop(scan, urban_options(true), seed);
    auto b = pick_crop(scan, urban_options(true), seed);
    ASSERT_TRUE(a.ok()) << a.error().message;
    ASSERT_TRUE(b.ok());
    EXPECT_EQ(a->pose.centre, b->pose.centre);
    EXPECT_EQ(a->pose.yaw, b->pose.yaw);
    EXPECT_EQ(a->environment.rasterize(0.1).occupancy(), b->environment.rasterize(0.1).occupancy());
    for (const auto& c : corners(a->pose))
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(c[k], scan.bounds.min()[k] - 1e-9) << c.transpose();
        ASSERT_LE(c[k], scan.bounds.max()[k] + 1e-9) << c.transpose();
      }
    // Kept crops pass the filter: dense enough and a feasible start-goal pair.
    EXPECT_GE(a->ecs.density, 0.001);
    const VoxelMap inflated = a->environment.rasterize(0.1).inflated(0.3);
    EXPECT_FALSE(sample_problems(inflated, a->environment.record, 1, 3, 14).empty());
    poses.push_back(a->pose);
  }
  for (size_t i = 1; i < poses.size(); ++i) EXPECT_NE(poses[i].centre, poses[0].centre);
}

TEST(RealCrops, TheRecordRegeneratesTheCrop) {
  const Scan& scan = urban();
  auto pick = pick_crop(scan, urban_options(true), 7);
  ASSERT_TRUE(pick.ok()) << pick.error().message;
  const auto& params = pick->environment.record.params;
  EXPECT_EQ(params["source"], "urban.las");
  EXPECT_EQ(params["source_id"], scan.content_id);
  auto pose = crop_pose_from_json(params["crop"]);
  ASSERT_TRUE(pose.ok()) << pose.error().message;
  auto again = crop_environment(scan, *pose);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again->rasterize(0.1).occupancy(), pick->environment.rasterize(0.1).occupancy());
  EXPECT_EQ(compute_ecs(again->rasterize(0.2)).density, pick->ecs.density);
}

TEST(RealCrops, ImpossibleFiltersAndOversizedCropsAreErrors) {
  const Scan& scan = urban();
  CropSetOptions dense = urban_options(false);
  dense.filter.min_density = 0.9;
  dense.max_attempts = 5;
  auto none = pick_crop(scan, dense, 1);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("5 attempts"), std::string::npos);
  EXPECT_NE(none.error().message.find("trivial"), std::string::npos);
  CropSetOptions huge = urban_options(false);
  huge.size = {200, 10, 5};
  auto too_big = pick_crop(scan, huge, 1);
  ASSERT_FALSE(too_big.ok());
  EXPECT_NE(too_big.error().message.find("does not fit in urban.las"), std::string::npos);
}

// Crops of an octree keep coarse leaves whole: each one fills every cell it covers, turned or not.
TEST(RealCrops, OctreeCropsOfARealBuilding) {
  auto scan = read_scan_file(test::real_scan("geb079.bt"));
  ASSERT_TRUE(scan.ok()) << scan.error().message;
  CropSetOptions o;
  o.size = {8, 4, std::min(2.5, scan->bounds.sizes().z())};
  o.yaw = true;
  o.filter.min_problem_distance = 5;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    auto pick = pick_crop(*scan, o, seed);
    ASSERT_TRUE(pick.ok()) << pick.error().message;
    for (const auto& c : corners(pick->pose))
      for (int k = 0; k < 3; ++k) {
        ASSERT_GE(c[k], scan->bounds.min()[k] - 1e-9);
        ASSERT_LE(c[k], scan->bounds.max()[k] + 1e-9);
      }
    EXPECT_GT(pick->environment.record.params["occupied_leaves"].get<int>(), 0);
    EXPECT_GE(pick->ecs.density, o.filter.min_density);
  }
}

}  // namespace
}  // namespace mpb
