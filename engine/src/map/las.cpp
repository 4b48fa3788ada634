#include "mpbench/map/las.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

namespace mpb {
namespace {

Error las_error(const std::string& message) {
  return {"parse", "las: " + message};
}

// LAS is little-endian throughout; the header fields are read at their specified offsets.
template <typename T>
T read_le(std::string_view bytes, size_t at) {
  uint8_t raw[sizeof(T)];
  std::memcpy(raw, bytes.data() + at, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(T));
  T v;
  std::memcpy(&v, raw, sizeof(T));
  return v;
}

// Public header block sizes per minor version: 1.0 - 1.2 end after the min/max block, 1.3 adds
// the waveform start, 1.4 the extended variable length records and the 64-bit counts.
constexpr uint32_t kHeader12 = 227, kHeader13 = 235, kHeader14 = 375;
constexpr size_t kVlrHeader = 54;
// The highest point format each minor version defines (1.0 and 1.1: 0 - 1; 1.2: 0 - 3, ...).
constexpr std::array<int, 5> kMaxFormat = {1, 1, 3, 5, 10};

bool is_laszip_vlr(std::string_view bytes, size_t at) {
  // LASzip registers user id "laszip encoded" with record id 22204.
  const std::string_view user = bytes.substr(at + 2, 16);
  return user.substr(0, 14) == "laszip encoded" && read_le<uint16_t>(bytes, at + 18) == 22204;
}

}  // namespace

int las_min_record_length(int point_format) {
  static constexpr std::array<int, 11> kLength = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  return point_format >= 0 && point_format <= 10 ? kLength[point_format] : 0;
}

Result<LasHeader> read_las_header(std::string_view bytes) {
  if (bytes.size() < 4 || bytes.substr(0, 4) != "LASF")
    return las_error("not a LAS file (no 'LASF' signature)");
  if (bytes.size() < kHeader12)
    return las_error("the header is truncated (" + std::to_string(bytes.size()) +
                     " bytes; a LAS header has at least 227)");
  LasHeader h;
  h.version_major = static_cast<uint8_t>(bytes[24]);
  h.version_minor = static_cast<uint8_t>(bytes[25]);
  if (h.version_major != 1 || h.version_minor > 4)
    return las_error("version " + std::to_string(h.version_major) + "." +
                     std::to_string(h.version_minor) + " is not LAS 1.0 - 1.4");
  h.header_size = read_le<uint16_t>(bytes, 94);
  h.offset_to_points = read_le<uint32_t>(bytes, 96);
  h.vlr_count = read_le<uint32_t>(bytes, 100);
  const uint8_t format_byte = static_cast<uint8_t>(bytes[104]);
  h.record_length = read_le<uint16_t>(bytes, 105);
  // LASzip marks compressed point data by setting bit 7 (and in some versions bit 6) of the
  // format id; the points are then not records at all.
  if (format_byte & 0xC0)
    return las_error("the point data is LASzip-compressed (LAZ); decompress it to LAS first");
  h.point_format = format_byte;
  const uint32_t needed_header = h.version_minor >= 4   ? kHeader14
                                 : h.version_minor == 3 ? kHeader13
                                                        : kHeader12;
  if (h.header_size < needed_header)
    return las_error("header size " + std::to_string(h.header_size) + " is below the " +
                     std::to_string(needed_header) + " bytes LAS 1." +
                     std::to_string(h.version_minor) + " requires");
  if (bytes.size() < h.header_size) return las_error("the header is truncated");
  if (h.point_format > kMaxFormat[h.version_minor])
    return las_error("point format " + std::to_string(h.point_format) +
                     " is not defined in LAS 1." + std::to_string(h.version_minor));
  if (h.record_length < las_min_record_length(h.point_format))
    return las_error("point record length " + std::to_string(h.record_length) + " is below the " +
                     std::to_string(las_min_record_length(h.point_format)) +
                     " bytes of point format " + std::to_string(h.point_format));
  if (h.offset_to_points < h.header_size)
    return las_error("the point data offset " + std::to_string(h.offset_to_points) +
                     " lies inside the header");
  if (h.offset_to_points > bytes.size())
    return las_error("the point data offset " + std::to_string(h.offset_to_points) +
                     " lies beyond the end of the file (" + std::to_string(bytes.size()) +
                     " bytes)");

  const uint64_t legacy_count = read_le<uint32_t>(bytes, 107);
  h.point_count = legacy_count;
  if (h.version_minor >= 4) {
    const uint64_t count = read_le<uint64_t>(bytes, 247);
    if (legacy_count != 0 && count != 0 && legacy_count != count)
      return las_error("the header's point counts disagree (legacy " +
                       std::to_string(legacy_count) + ", extended " + std::to_string(count) + ")");
    if (count != 0) h.point_count = count;
  }
  for (int a = 0; a < 3; ++a) {
    h.scale[a] = read_le<double>(bytes, 131 + 8 * a);
    h.offset[a] = read_le<double>(bytes, 155 + 8 * a);
    h.max[a] = read_le<double>(bytes, 179 + 16 * a);
    h.min[a] = read_le<double>(bytes, 187 + 16 * a);
  }
  if (!h.scale.allFinite() || (h.scale.array() == 0).any() || !h.offset.allFinite())
    return las_error("scale factors must be finite and non-zero and offsets finite");

  // The variable length records between the header and the points: a LASzip record means the
  // points are compressed even when the format id was left unmarked.
  size_t at = h.header_size;
  for (uint32_t i = 0; i < h.vlr_count; ++i) {
    if (at + kVlrHeader > h.offset_to_points)
      return las_error("variable length record " + std::to_string(i) + " of " +
                       std::to_string(h.vlr_count) + " runs into the point data");
    if (is_laszip_vlr(bytes, at))
      return las_error("the point data is LASzip-compressed (LAZ); decompress it to LAS first");
    at += kVlrHeader + read_le<uint16_t>(bytes, at + 20);
  }

  // 64-bit products: a count of 2^40 points times 67 bytes does not wrap to something small.
  const uint64_t available = bytes.size() - h.offset_to_points;
  const uint64_t length = static_cast<uint64_t>(h.record_length);
  if (h.point_count > available / length)
    return las_error("the header claims " + std::to_string(h.point_count) + " points of " +
                     std::to_string(length) + " bytes, but only " + std::to_string(available) +
                     " bytes of point data follow (truncated, or a lying header)");
  return h;
}

Result<LasCloud> read_las(std::string_view bytes, const LasReadOptions& options) {
  auto header = read_las_header(bytes);
  if (!header) return header.error();
  LasCloud cloud;
  cloud.header = *header;
  const LasHeader& h = cloud.header;
  if (h.point_count > options.max_points)
    return Error{"limit_exceeded",
                 "las: " + std::to_string(h.point_count) +
                     " points exceeds max_cloud_points = " + std::to_string(options.max_points)};
  std::array<bool, 256> drop{};
  for (int c : options.drop_classes)
    if (c >= 0 && c < 256) drop[static_cast<size_t>(c)] = true;
  // Formats 0 - 5 keep the class in the low 5 bits of byte 15 (the high bits are the synthetic,
  // key-point and withheld flags); formats 6 - 10 give it a whole byte at 16.
  const bool extended = h.point_format >= 6;
  const size_t class_at = extended ? 16 : 15;
  const uint8_t class_mask = extended ? 0xFF : 0x1F;

  cloud.points.reserve(static_cast<size_t>(h.point_count));
  for (uint64_t i = 0; i < h.point_count; ++i) {
    const size_t at = h.offset_to_points + static_cast<size_t>(i) * h.record_length;
    const uint8_t cls = static_cast<uint8_t>(bytes[at + class_at]) & class_mask;
    if (drop[cls]) {
      ++cloud.dropped;
      continue;
    }
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a)
      p[a] = static_cast<double>(read_le<int32_t>(bytes, at + 4 * a)) * h.scale[a] + h.offset[a];
    // Finite scales and offsets can still overflow (1e300 x 2^31): a header that puts a point
    // at infinity is refused, never a point silently lost.
    if (!p.allFinite())
      return las_error("point " + std::to_string(i + 1) +
                       ": scale x value + offset is not a finite coordinate (the header's scale "
                       "factors or offsets are out of range)");
    cloud.points.push_back(p);
  }
  return cloud;
}

}  // namespace mpb
