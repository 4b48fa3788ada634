// PCD (PCL's point-cloud format, version 0.7): ascii, binary and binary_compressed bodies, x/y/z
// of any numeric type. Our own reader rather than pcl::PCDReader, which sizes its buffers from
// the header before reading a byte (a 150-byte file claiming 1e8 points cost 1.1 GB) and reads
// only from files; tests/map/pcd_reader_test.cpp checks it against PCL's writer.
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>

#include "cloud_readers.hpp"
#include "mpbench/core/number_list.hpp"

namespace mpb::cloud {
namespace {

Error fail(const std::string& message) {
  return format_error("pcd", message);
}

struct Field {
  std::string name;
  char type = 'F';  // I (signed), U (unsigned) or F (floating point)
  size_t size = 4;  // bytes of one value
  size_t count = 1;
  size_t offset = 0;       // bytes from the start of a point (binary), or of the field (compressed)
  size_t first_value = 0;  // index of its first value among a point's values (ascii)
};

struct Header {
  std::vector<Field> fields;
  uint64_t points = 0;
  std::string data;  // ascii, binary or binary_compressed
  size_t point_step = 0;
  size_t values_per_point = 0;
  size_t body = 0;  // offset of the first byte after the DATA line
};

constexpr size_t kMaxFields = 1024;
constexpr uint64_t kMaxCount = 1 << 16;

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  Tokens t(line);
  for (std::string_view w = t.next(); !w.empty(); w = t.next()) words.push_back(w);
  return words;
}

bool valid_type(char type, size_t size) {
  if (type == 'F') return size == 4 || size == 8;
  if (type == 'I' || type == 'U') return size == 1 || size == 2 || size == 4 || size == 8;
  return false;
}

Result<Header> parse_header(std::string_view bytes, const AdmissionLimits& limits) {
  Header h;
  std::vector<std::string_view> fields, sizes, types, counts;
  std::optional<uint64_t> width, height, points;
  size_t pos = 0;
  while (h.data.empty()) {
    if (pos >= bytes.size()) return fail("not a PCD file (no DATA line in the header)");
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    const std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    const auto words = split_words(line);
    if (words.empty() || words[0][0] == '#') continue;
    const std::string_view key = words[0];
    const std::vector<std::string_view> values(words.begin() + 1, words.end());
    auto number = [&](std::optional<uint64_t>& out) -> Status {
      if (out) return fail("header line " + std::string(key) + " is given twice");
      if (values.size() != 1) return fail("bad " + std::string(key) + " line");
      out = parse_unsigned(values[0], UINT64_MAX);
      if (!out) return fail("bad " + std::string(key) + " '" + std::string(values[0]) + "'");
      return Ok{};
    };
    auto list = [&](std::vector<std::string_view>& out) -> Status {
      if (!out.empty()) return fail("header line " + std::string(key) + " is given twice");
      if (values.empty() || values.size() > kMaxFields)
        return fail(std::string(key) + " must list 1 to " + std::to_string(kMaxFields) +
                    " entries");
      out = values;
      return Ok{};
    };
    Status s = Ok{};
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS")
      s = list(fields);
    else if (key == "SIZE")
      s = list(sizes);
    else if (key == "TYPE")
      s = list(types);
    else if (key == "COUNT")
      s = list(counts);
    else if (key == "WIDTH")
      s = number(width);
    else if (key == "HEIGHT")
      s = number(height);
    else if (key == "POINTS")
      s = number(points);
    else if (key == "DATA") {
      if (values.size() != 1) return fail("bad DATA line");
      h.data = std::string(values[0]);
    } else {
      return fail("not a PCD file (unexpected header line '" + std::string(line.substr(0, 40)) +
                  "')");
    }
    if (!s) return s.error();
  }
  h.body = std::min(pos, bytes.size());
  if (h.data != "ascii" && h.data != "binary" && h.data != "binary_compressed")
    return fail("unknown DATA '" + h.data.substr(0, 40) + "' (ascii, binary or binary_compressed)");
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      (!counts.empty() && counts.size() != fields.size()))
    return fail("FIELDS, SIZE, TYPE and COUNT must list the same number of entries");
  if (!width) return fail("no WIDTH in the header");
  const auto n = checked_mul(*width, height.value_or(1));
  if (!n) return fail("WIDTH x HEIGHT does not fit in 64 bits");
  if (points && *points != *n) return fail("POINTS differs from WIDTH x HEIGHT");
  h.points = *n;
  if (auto s = admit_count("pcd: POINTS", "max_cloud_points", h.points, limits.max_cloud_points);
      !s)
    return s.error();
  for (size_t f = 0; f < fields.size(); ++f) {
    Field field;
    field.name = std::string(fields[f]);
    const auto size = parse_unsigned(sizes[f], 8);
    field.type = types[f].size() == 1 ? types[f][0] : '?';
    if (!size || !valid_type(field.type, *size))
      return fail("field '" + field.name + "': SIZE " + std::string(sizes[f]) + " TYPE " +
                  std::string(types[f]) + " is not a PCD type (F 4|8, I or U 1|2|4|8)");
    field.size = *size;
    const auto count =
        counts.empty() ? std::optional<uint64_t>(1) : parse_unsigned(counts[f], kMaxCount);
    if (!count || *count < 1) return fail("field '" + field.name + "': bad COUNT");
    field.count = *count;
    // At most 1024 fields x 65536 values x 8 bytes: no overflow.
    field.offset = h.point_step;
    field.first_value = h.values_per_point;
    h.point_step += field.size * field.count;
    h.values_per_point += field.count;
    h.fields.push_back(std::move(field));
  }
  return h;
}

double scalar_at(const uint8_t* p, const Field& f) {
  // PCD binary data is little-endian, as every host we build on.
  auto as = [p](auto v) {
    std::memcpy(&v, p, sizeof v);
    return static_cast<double>(v);
  };
  if (f.type == 'F') return f.size == 4 ? as(float{}) : as(double{});
  if (f.type == 'I') {
    switch (f.size) {
      case 1:
        return as(int8_t{});
      case 2:
        return as(int16_t{});
      case 4:
        return as(int32_t{});
      default:
        return as(int64_t{});
    }
  }
  switch (f.size) {
    case 1:
      return as(uint8_t{});
    case 2:
      return as(uint16_t{});
    case 4:
      return as(uint32_t{});
    default:
      return as(uint64_t{});
  }
}

// LZF (liblzf's format, as PCL's binary_compressed uses it): a control byte below 32 starts a
// literal run of control + 1 bytes; otherwise its top 3 bits are a length (7: plus the next byte)
// and the rest, with the next byte, a back-reference offset. Exactly `out.size()` bytes must come
// out; anything else is an error, never a read or write out of bounds.
bool lzf_decompress(std::string_view in, std::vector<uint8_t>& out) {
  size_t ip = 0, op = 0;
  while (ip < in.size()) {
    const unsigned ctrl = static_cast<uint8_t>(in[ip++]);
    if (ctrl < 32) {
      const size_t run = ctrl + 1;
      if (run > in.size() - ip || run > out.size() - op) return false;
      std::memcpy(out.data() + op, in.data() + ip, run);
      ip += run;
      op += run;
      continue;
    }
    size_t len = ctrl >> 5;
    if (ip >= in.size()) return false;
    if (len == 7) {
      len += static_cast<uint8_t>(in[ip++]);
      if (ip >= in.size()) return false;
    }
    const size_t back = ((ctrl & 31u) << 8) + static_cast<uint8_t>(in[ip++]) + 1;
    len += 2;
    if (back > op || len > out.size() - op) return false;
    for (size_t k = 0; k < len; ++k, ++op) out[op] = out[op - back];  // may overlap: byte-wise
  }
  return op == out.size();
}

// The fields named x, y and z (their first values are the point's coordinates).
using Axes = std::array<const Field*, 3>;
Result<Axes> find_axes(const Header& h) {
  Axes axis{nullptr, nullptr, nullptr};
  for (const auto& f : h.fields)
    for (int a = 0; a < 3; ++a)
      if (f.name.size() == 1 && f.name[0] == 'x' + a) axis[a] = &f;
  for (int a = 0; a < 3; ++a)
    if (!axis[a]) return fail(std::string("no '") + char('x' + a) + "' field");
  return axis;
}

// Binary bodies, point-major (binary: x y z of point 0, then of point 1, ...) or field-major
// (binary_compressed, once decompressed: every point's x, then every y, ...). `data` holds
// h.points x h.point_step bytes.
Points read_fields(const uint8_t* data, const Header& h, const Axes& axis, bool field_major) {
  // Where field f's value of point i starts: data + i * stride + start.
  size_t stride[3], start[3];
  for (int a = 0; a < 3; ++a) {
    stride[a] = field_major ? axis[a]->size * axis[a]->count : h.point_step;
    start[a] = field_major ? h.points * axis[a]->offset : axis[a]->offset;
  }
  Points points;
  points.reserve(h.points);
  for (uint64_t i = 0; i < h.points; ++i) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = scalar_at(data + i * stride[a] + start[a], *axis[a]);
    if (p.allFinite()) points.push_back(p);
  }
  return points;
}

Result<Points> read_binary(std::string_view body, const Header& h, const Axes& axis) {
  const auto needed = checked_mul(h.points, h.point_step);
  if (!needed || *needed > body.size())
    return fail("binary data is truncated: " + std::to_string(h.points) + " points of " +
                std::to_string(h.point_step) + " bytes need more than the " +
                std::to_string(body.size()) + " bytes present");
  return read_fields(reinterpret_cast<const uint8_t*>(body.data()), h, axis, false);
}

Result<Points> read_compressed(std::string_view body, const Header& h, const Axes& axis) {
  if (h.points == 0) return Points{};
  if (body.size() < 8) return fail("compressed data is truncated");
  uint32_t compressed = 0, raw = 0;
  std::memcpy(&compressed, body.data(), 4);
  std::memcpy(&raw, body.data() + 4, 4);
  if (compressed > body.size() - 8) return fail("compressed data is truncated");
  const auto needed = checked_mul(h.points, h.point_step);
  if (!needed || raw != *needed) return fail("compressed data does not match the point count");
  // One LZF back-reference turns 3 bytes into at most 264: a larger claim is a lie, refused
  // before the buffer is allocated.
  if (raw > uint64_t{88} * compressed)
    return fail("compressed data of " + std::to_string(compressed) + " bytes cannot expand to " +
                std::to_string(raw));
  std::vector<uint8_t> data(raw);
  if (!lzf_decompress(body.substr(8, compressed), data))
    return fail("compressed data is corrupt (LZF)");
  return read_fields(data.data(), h, axis, true);
}

Result<Points> read_ascii(std::string_view body, const Header& h, const Axes& axis) {
  // Every value is at least one character and one separator: a count the body cannot hold is
  // refused before anything is reserved for it.
  const auto values = checked_mul(h.points, h.values_per_point);
  if (!values || *values > body.size() / 2 + 1)
    return fail("ascii data is truncated: " + std::to_string(h.points) + " points cannot fit in " +
                std::to_string(body.size()) + " bytes");
  Tokens tokens(body);
  std::vector<std::string_view> point(h.values_per_point);
  Points points;
  points.reserve(h.points);
  for (uint64_t i = 0; i < h.points; ++i) {
    for (auto& v : point) {
      v = tokens.next();
      if (v.empty())
        return fail("ascii data is truncated at point " + std::to_string(i + 1) + " of " +
                    std::to_string(h.points));
    }
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a)
      if (!parse_coordinate(point[axis[a]->first_value], p[a]))
        return fail("point " + std::to_string(i + 1) + ": '" +
                    std::string(point[axis[a]->first_value].substr(0, 40)) + "' is not a number");
    if (p.allFinite()) points.push_back(p);
  }
  return points;
}

}  // namespace

Result<Points> read_pcd(std::string_view bytes, const AdmissionLimits& limits) {
  auto header = parse_header(bytes, limits);
  if (!header) return header.error();
  const auto axis = find_axes(*header);
  if (!axis) return axis.error();
  const std::string_view body = bytes.substr(header->body);
  if (header->data == "binary") return read_binary(body, *header, *axis);
  if (header->data == "binary_compressed") return read_compressed(body, *header, *axis);
  return read_ascii(body, *header, *axis);
}

}  // namespace mpb::cloud
