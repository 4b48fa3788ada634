// PLY (Turk's polygon format): ascii, binary little and big endian; x/y/z of any scalar type;
// other properties, list properties and elements before "vertex" are skipped. Our own reader,
// since PCL's rejects double coordinates. Element counts are checked against the bytes that
// follow before any is read, so `element face 1000000000000000000` is an error at once.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <optional>

#include "cloud_readers.hpp"
#include "mpbench/core/number_list.hpp"

namespace mpb::cloud {
namespace {

Error ply_fail(const std::string& message) {
  return format_error("ply", message);
}

enum class Format { ascii, little, big };

struct Property {
  std::string name;
  size_t size = 0;       // bytes of the scalar, or of a list's items
  char kind = 'f';       // 'i' signed, 'u' unsigned, 'f' floating point
  size_t list_size = 0;  // non-zero for list properties: bytes of the item count
  char list_kind = 'u';
};

struct Element {
  std::string name;
  uint64_t count = 0;
  std::vector<Property> properties;
};

constexpr size_t kMaxProperties = 1024;
constexpr uint64_t kMaxListItems = 1'000'000;

// The PLY scalar type names, with their size and kind; false for an unknown name.
bool scalar_type(std::string_view t, size_t& size, char& kind) {
  struct Type {
    std::string_view name;
    size_t size;
    char kind;
  };
  static constexpr Type kTypes[] = {
      {"char", 1, 'i'},  {"int8", 1, 'i'},    {"uchar", 1, 'u'},  {"uint8", 1, 'u'},
      {"short", 2, 'i'}, {"int16", 2, 'i'},   {"ushort", 2, 'u'}, {"uint16", 2, 'u'},
      {"int", 4, 'i'},   {"int32", 4, 'i'},   {"uint", 4, 'u'},   {"uint32", 4, 'u'},
      {"float", 4, 'f'}, {"float32", 4, 'f'}, {"double", 8, 'f'}, {"float64", 8, 'f'}};
  for (const auto& type : kTypes)
    if (type.name == t) {
      size = type.size;
      kind = type.kind;
      return true;
    }
  return false;
}

double binary_value(const char* p, size_t size, char kind, bool swap) {
  uint8_t raw[8];
  std::memcpy(raw, p, size);
  if (swap) std::reverse(raw, raw + size);
  auto as = [&raw](auto v) {
    std::memcpy(&v, raw, sizeof v);
    return static_cast<double>(v);
  };
  if (kind == 'f') return size == 4 ? as(float{}) : as(double{});
  if (kind == 'i') return size == 1 ? as(int8_t{}) : size == 2 ? as(int16_t{}) : as(int32_t{});
  return size == 1 ? as(uint8_t{}) : size == 2 ? as(uint16_t{}) : as(uint32_t{});
}

struct PlyHeader {
  Format format = Format::ascii;
  std::vector<Element> elements;
  size_t body = 0;
};

Result<PlyHeader> parse_header(std::string_view bytes) {
  if (bytes.substr(0, 3) != "ply") return ply_fail("not a PLY file (no 'ply' magic)");
  PlyHeader h;
  std::optional<Format> format;
  size_t pos = 0;
  bool first = true;
  for (;;) {
    if (pos >= bytes.size()) return ply_fail("not a PLY file (no 'end_header' line)");
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) return ply_fail("header is not terminated by a newline");
    std::string_view line = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    Tokens words(line);
    const std::string_view word = words.next();
    if (first) {
      if (word != "ply" || !words.next().empty())
        return ply_fail("not a PLY file (bad first line)");
      first = false;
      continue;
    }
    if (word == "end_header") break;
    if (word.empty() || word == "comment" || word == "obj_info") continue;
    auto bad_line = [&] {
      return ply_fail("bad header line '" + std::string(line.substr(0, 60)) + "'");
    };
    if (word == "format") {
      const std::string_view f = words.next();
      if (f == "ascii")
        format = Format::ascii;
      else if (f == "binary_little_endian")
        format = Format::little;
      else if (f == "binary_big_endian")
        format = Format::big;
      else
        return ply_fail("unknown format '" + std::string(f.substr(0, 40)) + "'");
    } else if (word == "element") {
      Element e;
      e.name = std::string(words.next());
      const auto count = parse_unsigned(words.next(), UINT64_MAX);
      if (e.name.empty() || !count || !words.next().empty()) return bad_line();
      e.count = *count;
      h.elements.push_back(std::move(e));
    } else if (word == "property") {
      if (h.elements.empty()) return ply_fail("property before any element");
      if (h.elements.back().properties.size() >= kMaxProperties)
        return ply_fail("more than " + std::to_string(kMaxProperties) +
                        " properties in an element");
      Property p;
      std::string_view type = words.next();
      if (type == "list") {
        if (!scalar_type(words.next(), p.list_size, p.list_kind) || p.list_kind == 'f')
          return bad_line();
        type = words.next();
      }
      p.name = std::string(words.next());
      if (p.name.empty() || !scalar_type(type, p.size, p.kind) || !words.next().empty())
        return bad_line();
      h.elements.back().properties.push_back(std::move(p));
    } else {
      return ply_fail("unexpected header line '" + std::string(line.substr(0, 60)) + "'");
    }
  }
  if (!format) return ply_fail("no format line");
  h.format = *format;
  h.body = pos;
  return h;
}

// Reads the body value by value: from text tokens, or from binary fields.
class Body {
 public:
  Body(std::string_view bytes, Format format)
      : bytes_(bytes),
        format_(format),
        tokens_(bytes),
        swap_((format == Format::big) != (std::endian::native == std::endian::big)) {}

  // The next scalar of `size` bytes and `kind`; false at the end of the data or on a bad token.
  bool value(size_t size, char kind, double& out, std::string& why) {
    if (format_ == Format::ascii) {
      const std::string_view token = tokens_.next();
      if (token.empty()) {
        why = "truncated";
        return false;
      }
      if (!parse_coordinate(token, out)) {
        // Appended piece by piece: GCC 12 warns (-Wrestrict, a false positive) on "'" + s.
        why.assign(1, '\'').append(token.substr(0, 40)).append("' is not a number");
        return false;
      }
      return true;
    }
    if (bytes_.size() - pos_ < size) {
      why = "truncated";
      return false;
    }
    out = binary_value(bytes_.data() + pos_, size, kind, swap_);
    pos_ += size;
    return true;
  }

  // The fewest bytes `count` elements of this kind can take, or nothing if they cannot fit.
  bool can_hold(const Element& e) const {
    uint64_t per_element = 0;
    for (const auto& p : e.properties) per_element += p.list_size ? p.list_size : p.size;
    // ascii: each value is at least one character and one separator.
    if (format_ == Format::ascii) per_element = 2 * e.properties.size();
    const uint64_t left =
        format_ == Format::ascii ? tokens_.remaining_bytes() + 1 : bytes_.size() - pos_;
    const auto needed = checked_mul(e.count, per_element);
    return needed && *needed <= left;
  }

 private:
  std::string_view bytes_;
  Format format_;
  Tokens tokens_;
  bool swap_;
  size_t pos_ = 0;
};

}  // namespace

Result<Points> read_ply(std::string_view bytes, const AdmissionLimits& limits) {
  auto header = parse_header(bytes);
  if (!header) return header.error();
  Body body(bytes.substr(header->body), header->format);
  for (const Element& e : header->elements) {
    const bool is_vertex = e.name == "vertex";
    int axis_of[kMaxProperties];
    int found = 0;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const auto& name = e.properties[k].name;
      axis_of[k] = -1;
      if (name.size() == 1 && name[0] >= 'x' && name[0] <= 'z' && !e.properties[k].list_size) {
        axis_of[k] = name[0] - 'x';
        ++found;
      }
    }
    if (is_vertex && found != 3) return ply_fail("vertex element lacks x, y and z properties");
    if (is_vertex)
      if (auto s = admit_count("ply: vertex count", "max_cloud_points", e.count,
                               limits.max_cloud_points);
          !s)
        return s.error();
    if (e.properties.empty()) continue;  // an element without properties has no data
    if (!body.can_hold(e))
      return ply_fail("element '" + e.name + "' claims " + std::to_string(e.count) +
                      " entries, more than the data that follows can hold (truncated?)");
    Points points;
    if (is_vertex) points.reserve(e.count);
    std::string why;
    for (uint64_t i = 0; i < e.count; ++i) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& prop = e.properties[k];
        uint64_t items = 1;
        if (prop.list_size) {
          double n = 0;
          if (!body.value(prop.list_size, prop.list_kind, n, why))
            return ply_fail(why + " list in element '" + e.name + "'");
          if (!(n >= 0 && n <= double(kMaxListItems)) || n != static_cast<double>(uint64_t(n)))
            return ply_fail("bad list length in element '" + e.name + "'");
          items = static_cast<uint64_t>(n);
        }
        for (uint64_t item = 0; item < items; ++item) {
          double v = 0;
          if (!body.value(prop.size, prop.kind, v, why))
            return ply_fail(why + " data in element '" + e.name + "'");
          if (axis_of[k] >= 0) p[axis_of[k]] = v;
        }
      }
      if (is_vertex && p.allFinite()) points.push_back(p);
    }
    if (is_vertex) return points;  // nothing after the vertices is needed
  }
  return ply_fail("no vertex element");
}

}  // namespace mpb::cloud
