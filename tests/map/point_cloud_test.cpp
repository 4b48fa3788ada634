#include "mpbench/map/point_cloud.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include "binary_append.hpp"

namespace mpb {
namespace {

// Three points whose cells are easy to count by hand at 0.5 m. Their bounding box
// [0.1, 2.0] x [0.1, 1.0] x [0.1, 1.0] (extent 1.9 x 0.9 x 0.9, centre (1.05, 0.55, 0.55)) is
// centred in round(extent / 0.5) + 1 = (5, 3, 3) cells, i.e. from origin (-0.2, -0.2, -0.2):
// (0.1, 0.1, 0.1) -> (0, 0, 0); (1.2, 0.7, 0.4) -> (2, 1, 1); (2.0, 1.0, 1.0) -> (4, 2, 2).
const std::vector<Eigen::Vector3d> kPoints = {{0.1, 0.1, 0.1}, {1.2, 0.7, 0.4}, {2.0, 1.0, 1.0}};

void expect_three_points(const Result<Environment>& env) {
  ASSERT_TRUE(env.ok()) << env.error().message;
  EXPECT_EQ(env->record.kind, "real");
  EXPECT_TRUE(env->origin.isApprox(Eigen::Vector3d(-0.2, -0.2, -0.2), 1e-6))
      << env->origin.transpose();
  const VoxelMap m = env->rasterize(0.5);
  EXPECT_EQ(m.dims(), Eigen::Vector3i(5, 3, 3));
  EXPECT_EQ(m.occupied_count(), 3u);
  EXPECT_TRUE(m.occupied(Eigen::Vector3i(0, 0, 0)));
  EXPECT_TRUE(m.occupied(Eigen::Vector3i(2, 1, 1)));
  EXPECT_TRUE(m.occupied(Eigen::Vector3i(4, 2, 2)));
}

const double kRes = 0.5;  // the resolution the readers' tests build their environments for

using test::append_binary;

std::string pcd_header(const std::string& data, const std::string& fields = "x y z",
                       const std::string& size = "4 4 4", const std::string& type = "F F F",
                       const std::string& count = "1 1 1", size_t n = 3) {
  return "# .PCD v0.7\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " + type +
         "\nCOUNT " + count + "\nWIDTH " + std::to_string(n) +
         "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) + "\nDATA " + data +
         "\n";
}

TEST(PointCloud, PcdAscii) {
  std::string pcd = pcd_header("ascii");
  for (const auto& p : kPoints)
    pcd += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  expect_three_points(environment_from_cloud_bytes(pcd, "pcd", std::nullopt, kRes));
}

TEST(PointCloud, PcdBinaryWithDoublesAndAnExtraField) {
  std::string pcd = pcd_header("binary", "x y z intensity", "8 8 8 4", "F F F F", "1 1 1 1");
  for (const auto& p : kPoints) {
    append_binary(pcd, p.x());
    append_binary(pcd, p.y());
    append_binary(pcd, p.z());
    append_binary(pcd, 7.0f);
  }
  expect_three_points(environment_from_cloud_bytes(pcd, "pcd", std::nullopt, kRes));
}

TEST(PointCloud, PcdBinaryCompressed) {
  // binary_compressed stores each field's values together (all x, then all y, then all z),
  // LZF-compressed. A stream of literal runs (control byte = run length - 1 < 32) is valid LZF.
  std::string raw;
  for (int a = 0; a < 3; ++a)
    for (const auto& p : kPoints) append_binary(raw, static_cast<float>(p[a]));
  std::string lzf;
  for (size_t at = 0; at < raw.size(); at += 32) {
    const size_t n = std::min<size_t>(32, raw.size() - at);
    lzf += static_cast<char>(n - 1);
    lzf += raw.substr(at, n);
  }
  std::string pcd = pcd_header("binary_compressed");
  append_binary(pcd, static_cast<uint32_t>(lzf.size()));
  append_binary(pcd, static_cast<uint32_t>(raw.size()));
  pcd += lzf;
  expect_three_points(environment_from_cloud_bytes(pcd, "pcd", std::nullopt, kRes));
}

TEST(PointCloud, PlyAsciiFloat) {
  std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nproperty uchar red\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  for (const auto& p : kPoints)
    ply += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) +
           " 255\n";
  ply += "3 0 1 2\n";
  expect_three_points(environment_from_cloud_bytes(ply, "ply", std::nullopt, kRes));
}

TEST(PointCloud, PlyBinaryDoubleAfterAnotherElement) {
  // PCL's PLY reader rejects double coordinates; ours reads them, and skips an element with a
  // list property that precedes the vertices.
  std::string ply =
      "ply\r\nformat binary_little_endian 1.0\r\nelement camera 1\r\n"
      "property list uchar float params\r\nelement vertex 3\r\nproperty double x\r\n"
      "property double y\r\nproperty double z\r\nend_header\r\n";
  append_binary(ply, static_cast<uint8_t>(2));
  append_binary(ply, 1.5f);
  append_binary(ply, 2.5f);
  for (const auto& p : kPoints) {
    append_binary(ply, p.x());
    append_binary(ply, p.y());
    append_binary(ply, p.z());
  }
  expect_three_points(environment_from_cloud_bytes(ply, "ply", std::nullopt, kRes));
}

TEST(PointCloud, PlyBinaryBigEndianFloat) {
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float z\nproperty float y\n"
      "property float x\nend_header\n";
  for (const auto& p : kPoints) {
    append_binary(ply, static_cast<float>(p.z()), true);
    append_binary(ply, static_cast<float>(p.y()), true);
    append_binary(ply, static_cast<float>(p.x()), true);
  }
  expect_three_points(environment_from_cloud_bytes(ply, "ply", std::nullopt, kRes));
}

TEST(PointCloud, XyzWithCommentsCommasAndExtraColumns) {
  const std::string xyz = "# x y z\n0.1 0.1 0.1\n\n1.2,0.7,0.4,99\n  2.0\t1.0 1.0 # corner\n";
  expect_three_points(environment_from_cloud_bytes(xyz, "xyz", std::nullopt, kRes));
}

TEST(PointCloud, CropKeepsPointsInsideAndSetsTheGrid) {
  const std::string xyz = "0.1 0.1 0.1\n1.2 0.7 0.4\n2.0 1.0 1.0\n5 5 5\n";
  const Eigen::AlignedBox3d crop(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(2, 1, 1));
  auto env = environment_from_cloud_bytes(xyz, "xyz", crop);
  ASSERT_TRUE(env.ok()) << env.error().message;
  EXPECT_EQ(env->record.params["points"], 3);
  const VoxelMap m = env->rasterize(0.5);
  EXPECT_EQ(m.origin(), Eigen::Vector3d::Zero());
  EXPECT_EQ(m.dims(), Eigen::Vector3i(4, 2, 2));
  EXPECT_TRUE(m.occupied(Eigen::Vector3i(0, 0, 0)));
  EXPECT_TRUE(m.occupied(Eigen::Vector3i(2, 1, 0)));
  EXPECT_TRUE(m.occupied(Eigen::Vector3i(3, 1, 1)));  // on the far face: clamped
  EXPECT_EQ(m.occupied_count(), 3u);
}

TEST(PointCloud, BadInputsAreClearErrors) {
  auto message = [](const Result<Environment>& r) {
    return r.ok() ? std::string("(ok)") : r.error().message;
  };
  auto empty = environment_from_cloud_bytes("# nothing\n\n", "xyz", std::nullopt);
  EXPECT_NE(message(empty).find("empty"), std::string::npos) << message(empty);
  auto empty_pcd = environment_from_cloud_bytes(
      pcd_header("ascii", "x y z", "4 4 4", "F F F", "1 1 1", 0), "pcd", std::nullopt);
  EXPECT_NE(message(empty_pcd).find("empty"), std::string::npos) << message(empty_pcd);
  EXPECT_FALSE(environment_from_cloud_bytes("1 2 banana\n", "xyz", std::nullopt).ok());
  EXPECT_FALSE(environment_from_cloud_bytes("\x01\x02garbage", "pcd", std::nullopt).ok());
  EXPECT_FALSE(environment_from_cloud_bytes("garbage", "ply", std::nullopt).ok());
  std::string truncated = pcd_header("binary");
  append_binary(truncated, 1.0f);
  EXPECT_FALSE(environment_from_cloud_bytes(truncated, "pcd", std::nullopt).ok());
  std::string short_ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  append_binary(short_ply, 1.0f);
  EXPECT_NE(message(environment_from_cloud_bytes(short_ply, "ply", std::nullopt)).find("truncated"),
            std::string::npos);
  auto outside = environment_from_cloud_bytes(
      "0 0 0\n1 1 1\n", "xyz",
      Eigen::AlignedBox3d(Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(6, 6, 6)));
  EXPECT_NE(message(outside).find("contains none"), std::string::npos) << message(outside);
  EXPECT_FALSE(environment_from_cloud_bytes("0 0 0\n", "las", std::nullopt).ok());
  EXPECT_FALSE(environment_from_cloud_file("/nonexistent/cloud.pcd", std::nullopt).ok());
  EXPECT_FALSE(environment_from_cloud_file("/nonexistent/cloud.txt", std::nullopt).ok());
}

TEST(PointCloud, FlatCloudStillGetsOneCellPerAxis) {
  // Two points 1 m apart at 0.1 m are the centres of cells 0 and 10 of an 11-cell row.
  auto env = environment_from_cloud_bytes("0 0 0\n1 0 0\n", "xyz", std::nullopt, 0.1);
  ASSERT_TRUE(env.ok());
  const VoxelMap m = env->rasterize(0.1);
  EXPECT_EQ(m.dims(), Eigen::Vector3i(11, 1, 1));
  EXPECT_EQ(m.occupied_count(), 2u);
  EXPECT_TRUE(m.occupied(Eigen::Vector3i(0, 0, 0)));
  EXPECT_TRUE(m.occupied(Eigen::Vector3i(10, 0, 0)));
}

}  // namespace
}  // namespace mpb
