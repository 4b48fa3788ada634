// Issue 14's hostile inputs, one test per numbered item this area owns: each is refused with an
// error naming the limit (or read correctly), fast, and without allocating what it claims. Peak
// RSS is checked where a wrong answer would be an allocation (ctest runs every test in its own
// process, so the peak starts small).
#include <sys/resource.h>

#include <gtest/gtest.h>

#include <bit>
#include <cstring>

#include "binary_append.hpp"
#include "mpbench/core/limits.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/point_cloud.hpp"

namespace mpb {
namespace {

double peak_rss_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;  // KiB on Linux
}

// Runs `f` and checks the process peak grew by less than `mb`.
template <typename F>
void expect_small_peak(F&& f, double mb = 64) {
  const double before = peak_rss_mb();
  f();
  EXPECT_LT(peak_rss_mb() - before, mb) << "peak RSS grew by " << peak_rss_mb() - before << " MB";
}

using test::append_binary;

// Item 3: a CRC-valid .mpmap of 1 x 1 x 2 cells at resolution 419430.4 m.
TEST(HostileInput, Item3_HugeResolutionMpmapIsRefusedByItsResolution) {
  VoxelMap tiny(Eigen::Vector3d::Zero(), 419430.4, Eigen::Vector3i(1, 1, 2));
  tiny.set_occupied(Eigen::Vector3i(0, 0, 1));
  const std::string bytes = encode_mpmap(tiny);
  auto decoded = decode_mpmap(bytes);
  ASSERT_FALSE(decoded.ok());
  EXPECT_EQ(decoded.error().code, kLimitExceeded);
  EXPECT_NE(decoded.error().message.find("max_resolution"), std::string::npos)
      << decoded.error().message;
  // With the resolution allowed, the grids it implies are what gets refused: its 0.2 m ECS grid
  // is 2^21 x 2^21 x 2^22 cells.
  AdmissionLimits coarse;
  coarse.max_resolution = 1e6;
  auto map = decode_mpmap(bytes, coarse);
  ASSERT_TRUE(map.ok()) << map.error().message;
  expect_small_peak([&] {
    auto ecs = ecs_of_map(*map, 0.2, coarse);
    ASSERT_FALSE(ecs.ok());
    EXPECT_NE(ecs.error().message.find("max_grid_cells"), std::string::npos) << ecs.error().message;
  });
}

// Item 4: two points 419 km apart, imported at 0.1 m.
TEST(HostileInput, Item4_FarApartPointsAreRefusedBeforeTheGridIsAllocated) {
  expect_small_peak([] {
    auto env = environment_from_cloud_bytes("0 0 0\n209715.2 209715.2 419430.4\n", "xyz",
                                            std::nullopt, 0.1);
    ASSERT_TRUE(env.ok()) << env.error().message;
    auto admitted = admit_box("import", env->origin, env->size, 0.1, AdmissionLimits{});
    ASSERT_FALSE(admitted.ok());
    EXPECT_EQ(admitted.error().code, kLimitExceeded);
    EXPECT_NE(admitted.error().message.find("max_grid_cells"), std::string::npos);
    // A caller that skipped admission still cannot write out of bounds: the grid throws.
    EXPECT_THROW(env->rasterize(0.1), std::length_error);
  });
}

// Item 5: WIDTH x HEIGHT overflowing 64 bits (it was a signed overflow in the header check).
TEST(HostileInput, Item5_PcdWidthTimesHeightOverflowIsAnError) {
  const std::string pcd =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967296\nHEIGHT 4294967296\nDATA ascii\n1 2 "
      "3\n";
  auto r = read_cloud_bytes(pcd, "pcd");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("64 bits"), std::string::npos) << r.error().message;
  const std::string big =
      "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 9223372036854775807\nHEIGHT 1\nDATA ascii\n";
  EXPECT_EQ(read_cloud_bytes(big, "pcd").error().code, kLimitExceeded);
}

// Item 7: an element with a huge count before the vertices.
TEST(HostileInput, Item7_PlyElementCountsAreCheckedAgainstTheData) {
  // Without properties the element has no data at all: skipped, the vertices are read.
  const std::string no_props =
      "ply\nformat ascii 1.0\nelement face 1000000000000000000\nelement vertex 2\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 2 3\n";
  auto points = read_cloud_bytes(no_props, "ply");
  ASSERT_TRUE(points.ok()) << points.error().message;
  EXPECT_EQ(points->size(), 2u);
  // With a property it claims data the file does not hold: an error at once, ascii or binary.
  for (const char* format : {"ascii", "binary_little_endian"}) {
    const std::string claims = std::string("ply\nformat ") + format +
                               " 1.0\nelement face 1000000000000000000\n"
                               "property list uchar int vertex_indices\nelement vertex 1\n"
                               "property float x\nproperty float y\nproperty float z\nend_header\n";
    auto r = read_cloud_bytes(claims + std::string(64, '\0'), "ply");
    ASSERT_FALSE(r.ok()) << format;
    EXPECT_NE(r.error().message.find("claims"), std::string::npos) << r.error().message;
  }
  // The vertex count itself is a point count.
  const std::string many =
      "ply\nformat binary_little_endian 1.0\nelement vertex 100000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  EXPECT_EQ(read_cloud_bytes(many, "ply").error().code, kLimitExceeded);
}

// Item 8: a stored map at resolution 1e-300 (map problems never finished on it).
TEST(HostileInput, Item8_TinyResolutionMpmapIsRefused) {
  const VoxelMap tiny(Eigen::Vector3d::Zero(), 1e-300, Eigen::Vector3i(2, 2, 2));
  auto decoded = decode_mpmap(encode_mpmap(tiny));
  ASSERT_FALSE(decoded.ok());
  EXPECT_NE(decoded.error().message.find("min_resolution"), std::string::npos)
      << decoded.error().message;
  // And inflating such a map anyway (a caller that skipped admission) terminates.
  EXPECT_EQ(tiny.inflated(0.3).occupied_count(), 0u);
}

// Item 12: a 17-byte upload whose ECS grid (0.2 m) is 751^3 cells although its 1 m grid is small.
TEST(HostileInput, Item12_EveryGridOfAnUploadIsAdmitted) {
  auto env = environment_from_cloud_bytes("0 0 0\n150 150 150\n", "xyz", std::nullopt, 1.0);
  ASSERT_TRUE(env.ok());
  EXPECT_TRUE(admit_box("map", env->origin, env->size, 1.0, AdmissionLimits{}).ok());
  auto both = admit_map("map", env->origin, env->size, {1.0, 0.2, 0.0}, AdmissionLimits{});
  ASSERT_FALSE(both.ok());
  EXPECT_NE(both.error().message.find("ECS grid"), std::string::npos) << both.error().message;
}

// Item 13: a 150-byte PCD claiming 1e8 points.
TEST(HostileInput, Item13_PcdClaimingMorePointsThanItHoldsAllocatesNothing) {
  for (const char* data : {"ascii", "binary", "binary_compressed"}) {
    std::string pcd =
        std::string("# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\n") +
        "COUNT 1 1 1\nWIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\nDATA " + data + "\n";
    if (std::string(data) == "binary_compressed") {
      append_binary(pcd, uint32_t{16});
      append_binary(pcd, uint32_t{1200000000});
    }
    pcd += std::string(16, '\x01');
    AdmissionLimits generous;
    generous.max_cloud_points = 1'000'000'000;
    expect_small_peak([&] {
      // Over the default limit: refused by its claim.
      EXPECT_EQ(read_cloud_bytes(pcd, "pcd").error().code, kLimitExceeded) << data;
      // Under a generous one: refused because the bytes cannot hold the claim.
      auto r = read_cloud_bytes(pcd, "pcd", generous);
      ASSERT_FALSE(r.ok()) << data;
      EXPECT_EQ(r.error().code, "parse") << data << ": " << r.error().message;
    });
  }
}

// Item 16: points 1e12 apart used to collapse into a 1 x 10 x 10 map; now the grid is refused.
TEST(HostileInput, Item16_PointsTooFarApartAreRefusedNotCollapsed) {
  auto env = environment_from_cloud_bytes("0 0 0\n1e12 1 1\n", "xyz", std::nullopt, 0.1);
  ASSERT_TRUE(env.ok());
  auto admitted = admit_box("import", env->origin, env->size, 0.1, AdmissionLimits{});
  ASSERT_FALSE(admitted.ok());
  EXPECT_EQ(admitted.error().code, kLimitExceeded) << admitted.error().message;
  EXPECT_THROW(env->rasterize(0.1), std::length_error);
}

// Item 17: export -> import without a crop lost 56% of the cells (centres on cell boundaries).
TEST(HostileInput, Item17_ExportThenImportWithoutACropKeepsEveryCell) {
  for (uint64_t seed : {1, 2, 3}) {
    // A maze's border walls touch every face of the box, so the cloud's bounding box is the
    // map's: the round trip must give the same grid, cell for cell.
    const VoxelMap map = generate_environment("maze", {}, seed)->rasterize(0.1);
    auto points = read_cloud_bytes(encode_pcd(map), "pcd");
    ASSERT_TRUE(points.ok());
    auto env = environment_from_points(std::move(*points), std::nullopt, 0.1, {});
    ASSERT_TRUE(env.ok());
    const VoxelMap back = env->rasterize(0.1);
    EXPECT_EQ(back.dims(), map.dims());
    EXPECT_LT((back.origin() - map.origin()).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(back.occupancy(), map.occupancy()) << "seed " << seed;
  }
  // An obstacle map's cloud covers less than its box: the cells come back shifted by whole
  // cells, none lost or added.
  const VoxelMap map = generate_environment("obstacle", {}, 4)->rasterize(0.2);
  auto points = read_cloud_bytes(encode_pcd(map), "pcd");
  ASSERT_TRUE(points.ok());
  auto env = environment_from_points(std::move(*points), std::nullopt, 0.2, {});
  ASSERT_TRUE(env.ok());
  const VoxelMap back = env->rasterize(0.2);
  EXPECT_EQ(back.occupied_count(), map.occupied_count());
  for (size_t k = 0; k < back.cell_count(); ++k) {
    if (!back.occupied(k)) continue;
    const Eigen::Vector3i j = map.to_index(back.to_center(back.unlinear(k)));
    EXPECT_TRUE(map.in_bounds(j) && map.occupied(j)) << j.transpose();
  }
}

// Files that never end (pipes, devices) are read up to the limit, not forever.
TEST(HostileInput, EndlessFilesAreCutAtTheLimit) {
  expect_small_peak([] {
    auto r = read_file_bytes("/dev/zero", 8u << 20);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, kLimitExceeded);
  });
}

}  // namespace
}  // namespace mpb
