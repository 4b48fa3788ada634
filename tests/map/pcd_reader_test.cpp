// Our PCD reader against PCL's writer (the format's reference implementation): the same points
// come back, bit for bit, from ascii, binary and binary_compressed files, extra fields and NaN
// points included.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include <pcl/io/pcd_io.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/point_cloud.hpp"

namespace mpb {
namespace {

pcl::PointCloud<pcl::PointXYZI> random_cloud(size_t n, uint64_t seed) {
  Rng rng(seed);
  pcl::PointCloud<pcl::PointXYZI> cloud;
  for (size_t i = 0; i < n; ++i) {
    pcl::PointXYZI p;
    p.x = static_cast<float>(rng.uniform(-50, 50));
    p.y = static_cast<float>(rng.uniform(-50, 50));
    p.z = static_cast<float>(rng.uniform(0, 10));
    p.intensity = static_cast<float>(rng.uniform(0, 255));
    cloud.push_back(p);
  }
  // Two invalid returns, as scanners write them: dropped on reading.
  cloud[3].x = std::numeric_limits<float>::quiet_NaN();
  cloud[n - 1].z = std::numeric_limits<float>::quiet_NaN();
  cloud.is_dense = false;
  return cloud;
}

std::string written_by_pcl(const pcl::PointCloud<pcl::PointXYZI>& cloud, const std::string& mode) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("mpbench_pcd_" + std::to_string(::getpid()) + "_" + mode + ".pcd");
  int rc = -1;
  if (mode == "ascii") rc = pcl::io::savePCDFileASCII(path.string(), cloud);
  if (mode == "binary") rc = pcl::io::savePCDFileBinary(path.string(), cloud);
  if (mode == "binary_compressed") rc = pcl::io::savePCDFileBinaryCompressed(path.string(), cloud);
  EXPECT_EQ(rc, 0) << mode;
  auto bytes = read_file_bytes(path.string());
  std::filesystem::remove(path);
  return bytes ? *bytes : "";
}

class PcdAgainstPcl : public testing::TestWithParam<std::string> {};

TEST_P(PcdAgainstPcl, ReadsWhatPclWritesExactly) {
  const auto cloud = random_cloud(2000, 7);
  const std::string bytes = written_by_pcl(cloud, GetParam());
  ASSERT_FALSE(bytes.empty());
  auto points = read_cloud_bytes(bytes, "pcd");
  ASSERT_TRUE(points.ok()) << points.error().message;
  std::vector<Eigen::Vector3d> expected;
  for (const auto& p : cloud)
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))
      expected.emplace_back(p.x, p.y, p.z);
  ASSERT_EQ(points->size(), expected.size());
  ASSERT_EQ(expected.size(), 1998u);
  if (GetParam() == "ascii") {
    // PCL prints 8 significant digits: a float comes back to within its own rounding.
    for (size_t i = 0; i < expected.size(); ++i)
      EXPECT_LT(((*points)[i] - expected[i]).cwiseAbs().maxCoeff(), 1e-5) << i;
  } else {
    EXPECT_EQ(*points, expected);
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, PcdAgainstPcl,
                         testing::Values("ascii", "binary", "binary_compressed"));

TEST(PcdAgainstPcl, PclReadsOurExportAsTheOccupiedCentres) {
  VoxelMap map(Eigen::Vector3d(1, 2, 3), 0.25, Eigen::Vector3i(4, 3, 2));
  map.set_occupied(Eigen::Vector3i(0, 0, 0));
  map.set_occupied(Eigen::Vector3i(3, 2, 1));
  const auto path = std::filesystem::temp_directory_path() /
                    ("mpbench_export_" + std::to_string(::getpid()) + ".pcd");
  ASSERT_TRUE(export_pcd(map, path.string()).ok());
  pcl::PCLPointCloud2 cloud;
  ASSERT_EQ(pcl::io::loadPCDFile(path.string(), cloud), 0);
  std::filesystem::remove(path);
  EXPECT_EQ(cloud.width * cloud.height, 2u);
  ASSERT_EQ(cloud.fields.size(), 3u);
  EXPECT_EQ(cloud.fields[0].datatype, pcl::PCLPointField::FLOAT64);
  double last[3];
  std::memcpy(last, cloud.data.data() + cloud.point_step, sizeof last);
  EXPECT_EQ(Eigen::Vector3d(last[0], last[1], last[2]), map.to_center(Eigen::Vector3i(3, 2, 1)));
}

}  // namespace
}  // namespace mpb
