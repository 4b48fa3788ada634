#include "mpbench/map/las.hpp"

#include <gtest/gtest.h>

#include <cstring>

#include "map/real_scans.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/point_cloud.hpp"

namespace mpb {
namespace {

// A LAS writer for the tests, from the ASPRS layout: public header, optional VLRs, records.
struct LasPoint {
  int32_t x, y, z;
  uint8_t cls = 1;
};

template <typename T>
void put(std::string& s, size_t at, T v) {
  std::memcpy(s.data() + at, &v, sizeof(T));
}

std::string write_las(int minor, int format, const std::vector<LasPoint>& points,
                      Eigen::Vector3d scale, Eigen::Vector3d offset, int extra_bytes = 0,
                      bool legacy_count = true) {
  const uint16_t header = minor >= 4 ? 375 : minor == 3 ? 235 : 227;
  const uint16_t length = static_cast<uint16_t>(las_min_record_length(format) + extra_bytes);
  std::string s(header, '\0');
  std::memcpy(s.data(), "LASF", 4);
  s[24] = 1;
  s[25] = static_cast<char>(minor);
  put<uint16_t>(s, 94, header);
  put<uint32_t>(s, 96, header);
  put<uint32_t>(s, 100, 0);
  s[104] = static_cast<char>(format);
  put<uint16_t>(s, 105, length);
  put<uint32_t>(s, 107, legacy_count ? static_cast<uint32_t>(points.size()) : 0);
  for (int a = 0; a < 3; ++a) {
    put<double>(s, 131 + 8 * a, scale[a]);
    put<double>(s, 155 + 8 * a, offset[a]);
  }
  if (minor >= 4) put<uint64_t>(s, 247, points.size());
  for (const auto& p : points) {
    std::string r(length, '\0');
    put<int32_t>(r, 0, p.x);
    put<int32_t>(r, 4, p.y);
    put<int32_t>(r, 8, p.z);
    if (format >= 6)
      r[16] = static_cast<char>(p.cls);
    else
      r[15] = static_cast<char>(p.cls | 0x80);  // withheld flag set: must not leak into the class
    s += r;
  }
  return s;
}

const std::vector<LasPoint> kLasPoints = {{0, 0, 0, 1}, {150, -250, 1234, 2}, {-7, 8, -9, 7}};

TEST(Las, ScaleAndOffsetGiveMetres) {
  const Eigen::Vector3d scale(0.01, 0.001, 0.5), offset(500000.0, 4100000.0, -30.0);
  auto cloud = read_las(write_las(2, 3, kLasPoints, scale, offset));
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  ASSERT_EQ(cloud->points.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_DOUBLE_EQ(cloud->points[i].x(), kLasPoints[i].x * 0.01 + 500000.0);
    EXPECT_DOUBLE_EQ(cloud->points[i].y(), kLasPoints[i].y * 0.001 + 4100000.0);
    EXPECT_DOUBLE_EQ(cloud->points[i].z(), kLasPoints[i].z * 0.5 - 30.0);
  }
}

TEST(Las, EveryPointFormatOfEveryVersionReads) {
  const Eigen::Vector3d scale = Eigen::Vector3d::Constant(0.01), offset = Eigen::Vector3d::Zero();
  const int max_format[5] = {1, 1, 3, 5, 10};
  for (int minor = 0; minor <= 4; ++minor)
    for (int format = 0; format <= max_format[minor]; ++format)
      for (int extra : {0, 5}) {
        SCOPED_TRACE("1." + std::to_string(minor) + " format " + std::to_string(format) +
                     " extra bytes " + std::to_string(extra));
        auto cloud = read_las(write_las(minor, format, kLasPoints, scale, offset, extra),
                              {.drop_classes = {7}});
        ASSERT_TRUE(cloud.ok()) << cloud.error().message;
        ASSERT_EQ(cloud->points.size(), 2u);
        EXPECT_EQ(cloud->dropped, 1u);
        EXPECT_DOUBLE_EQ(cloud->points[1].z(), 12.34);
        EXPECT_EQ(cloud->header.point_format, format);
      }
}

TEST(Las, Las14UsesTheExtendedPointCount) {
  auto cloud = read_las(write_las(4, 6, kLasPoints, Eigen::Vector3d::Constant(0.01),
                                  Eigen::Vector3d::Zero(), 0, /*legacy_count=*/false));
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  EXPECT_EQ(cloud->header.point_count, 3u);
  EXPECT_EQ(cloud->points.size(), 3u);
  // Two counts that disagree are a lying header.
  std::string bad = write_las(4, 6, kLasPoints, Eigen::Vector3d::Constant(0.01), {0, 0, 0});
  put<uint32_t>(bad, 107, 2);
  auto refused = read_las(bad);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("disagree"), std::string::npos);
}

TEST(Las, FormatsOutsideTheirVersionAndShortRecordsAreRefused) {
  const Eigen::Vector3d s = Eigen::Vector3d::Constant(0.01), o = Eigen::Vector3d::Zero();
  std::string v12_format6 = write_las(2, 3, kLasPoints, s, o);
  v12_format6[104] = 6;
  EXPECT_NE(read_las(v12_format6).error().message.find("not defined in LAS 1.2"),
            std::string::npos);
  std::string short_record = write_las(2, 3, kLasPoints, s, o);
  put<uint16_t>(short_record, 105, 20);
  EXPECT_NE(read_las(short_record).error().message.find("below the 34 bytes"), std::string::npos);
  std::string version2 = write_las(2, 3, kLasPoints, s, o);
  version2[24] = 2;
  EXPECT_NE(read_las(version2).error().message.find("not LAS 1.0 - 1.4"), std::string::npos);
  std::string zero_scale = write_las(2, 3, kLasPoints, s, o);
  put<double>(zero_scale, 131, 0.0);
  EXPECT_FALSE(read_las(zero_scale).ok());
  std::string offset_in_header = write_las(2, 3, kLasPoints, s, o);
  put<uint32_t>(offset_in_header, 96, 100);
  EXPECT_NE(read_las(offset_in_header).error().message.find("inside the header"),
            std::string::npos);
  EXPECT_FALSE(read_las("PK\x03\x04 not a las file").ok());
}

TEST(Las, LyingPointCountsAreRefusedBeforeAllocating) {
  const Eigen::Vector3d s = Eigen::Vector3d::Constant(0.01), o = Eigen::Vector3d::Zero();
  std::string huge = write_las(4, 10, kLasPoints, s, o, 0, false);
  put<uint64_t>(huge, 247, uint64_t{1} << 62);  // 2^62 x 67 bytes would wrap a 64-bit product
  auto refused = read_las(huge);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("claims 4611686018427387904 points"), std::string::npos);
  std::string legacy = write_las(2, 0, kLasPoints, s, o);
  put<uint32_t>(legacy, 107, 0xFFFFFFFFu);
  EXPECT_NE(read_las(legacy).error().message.find("lying header"), std::string::npos);
  // Within the bytes but above the admission limit.
  LasReadOptions two;
  two.max_points = 2;
  auto limited = read_las(write_las(2, 0, kLasPoints, s, o), two);
  ASSERT_FALSE(limited.ok());
  EXPECT_EQ(limited.error().code, "limit_exceeded");
  // Every truncation of a valid file is an error or a prefix of whole records, never a crash.
  const std::string full = write_las(3, 5, kLasPoints, s, o);
  for (size_t n = 0; n < full.size(); ++n) {
    auto cut = read_las(std::string_view(full).substr(0, n));
    EXPECT_FALSE(cut.ok()) << "a file cut to " << n << " bytes was accepted";
  }
}

TEST(Las, LazIsRefusedWithTheFileName) {
  auto by_name = cloud_format_from_path("/data/tile_17.laz");
  ASSERT_FALSE(by_name.ok());
  EXPECT_NE(by_name.error().message.find("tile_17.laz"), std::string::npos);
  EXPECT_NE(by_name.error().message.find("LAZ"), std::string::npos);
  // Compressed point data inside a .las name: the format id's compression bit, or the LASzip VLR.
  std::string marked = write_las(2, 3, kLasPoints, Eigen::Vector3d::Constant(0.01), {0, 0, 0});
  marked[104] = static_cast<char>(3 | 0x80);
  EXPECT_NE(read_las(marked).error().message.find("LASzip"), std::string::npos);
  std::string with_vlr = write_las(2, 3, {}, Eigen::Vector3d::Constant(0.01), {0, 0, 0});
  std::string vlr(54, '\0');
  std::memcpy(vlr.data() + 2, "laszip encoded", 14);
  put<uint16_t>(vlr, 18, 22204);
  put<uint16_t>(vlr, 20, 0);
  with_vlr += vlr;
  put<uint32_t>(with_vlr, 96, static_cast<uint32_t>(with_vlr.size()));
  put<uint32_t>(with_vlr, 100, 1);
  EXPECT_NE(read_las(with_vlr).error().message.find("LASzip"), std::string::npos);
  // Through the file reader the message names the file.
  const std::string path = testing::TempDir() + "/compressed.las";
  ASSERT_TRUE(write_file_atomic(path, marked).ok());
  auto env = environment_from_cloud_file(path, std::nullopt);
  ASSERT_FALSE(env.ok());
  EXPECT_NE(env.error().message.find("compressed.las"), std::string::npos);
  EXPECT_NE(env.error().message.find("LASzip"), std::string::npos);
}

// A real airborne LiDAR tile no one here made (CGAL's example data, shipped in libcgal-demo):
// LAS 1.2, point format 3, UTM coordinates with a scale of ~1e-7 m.
TEST(Las, RealUrbanTile) {
  const std::string path = test::real_scan("urban.las");
  auto bytes = read_file_bytes(path);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  auto cloud = read_las(*bytes);
  ASSERT_TRUE(cloud.ok()) << cloud.error().message;
  const LasHeader& h = cloud->header;
  EXPECT_EQ(h.version_minor, 2);
  EXPECT_EQ(h.point_format, 3);
  ASSERT_EQ(cloud->points.size(), h.point_count);
  // Every point lies in the header's stated box (up to one scale step) ...
  for (const auto& p : cloud->points)
    for (int a = 0; a < 3; ++a) {
      ASSERT_GE(p[a], h.min[a] - h.scale[a]);
      ASSERT_LE(p[a], h.max[a] + h.scale[a]);
    }
  // ... and the cloud spans it: the extremes are points of the file.
  Eigen::AlignedBox3d box;
  for (const auto& p : cloud->points) box.extend(p);
  EXPECT_NEAR(box.min().x(), h.min.x(), 1e-3);
  EXPECT_NEAR(box.max().z(), h.max.z(), 1e-3);
  // The classification filter drops exactly the records of that class (counted from the raw
  // bytes here: class in the low five bits of byte 15 of each 34-byte record).
  uint64_t ground = 0;
  for (uint64_t i = 0; i < h.point_count; ++i)
    ground += ((*bytes)[h.offset_to_points + i * h.record_length + 15] & 0x1F) == 2;
  EXPECT_GT(ground, 0u);
  auto no_ground = read_las(*bytes, {.drop_classes = {2}});
  ASSERT_TRUE(no_ground.ok());
  EXPECT_EQ(no_ground->dropped, ground);
  EXPECT_EQ(no_ground->points.size(), h.point_count - ground);
  // Re-encoded as LAS 1.4 point format 6 (64-bit count only), the same points come back.
  std::vector<LasPoint> raw;
  for (uint64_t i = 0; i < h.point_count; ++i) {
    LasPoint p;
    std::memcpy(&p.x, bytes->data() + h.offset_to_points + i * h.record_length, 4);
    std::memcpy(&p.y, bytes->data() + h.offset_to_points + i * h.record_length + 4, 4);
    std::memcpy(&p.z, bytes->data() + h.offset_to_points + i * h.record_length + 8, 4);
    raw.push_back(p);
  }
  auto again = read_las(write_las(4, 6, raw, h.scale, h.offset, 0, false));
  ASSERT_TRUE(again.ok()) << again.error().message;
  ASSERT_EQ(again->points.size(), cloud->points.size());
  for (size_t i = 0; i < raw.size(); ++i) ASSERT_EQ(again->points[i], cloud->points[i]);
}

TEST(Las, RealFilesImportAsMaps) {
  for (const char* name : {"urban.las", "pig_points.las", "oni.las"}) {
    SCOPED_TRACE(name);
    auto env = environment_from_cloud_file(test::real_scan(name), std::nullopt);
    ASSERT_TRUE(env.ok()) << env.error().message;
    EXPECT_EQ(env->record.kind, "real");
    EXPECT_GT(env->rasterize(0.5).occupied_count(), 0u);
  }
}

}  // namespace
}  // namespace mpb
