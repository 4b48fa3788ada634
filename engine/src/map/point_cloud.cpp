#include "mpbench/map/point_cloud.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include <pcl/PCLPointCloud2.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include "mpbench/map/las.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace mpb {
namespace {

using Points = std::vector<Eigen::Vector3d>;

Error cloud_error(const std::string& format, const std::string& message) {
  return {"parse", format + ": " + message};
}

// ---- PCD through PCL -------------------------------------------------------------------------

// Reads one scalar of PCL field type `datatype` at `p` as a double.
bool read_scalar(const uint8_t* p, uint8_t datatype, double& out) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: {
      int8_t v;
      std::memcpy(&v, p, 1);
      out = v;
      return true;
    }
    case pcl::PCLPointField::UINT8: {
      uint8_t v;
      std::memcpy(&v, p, 1);
      out = v;
      return true;
    }
    case pcl::PCLPointField::INT16: {
      int16_t v;
      std::memcpy(&v, p, 2);
      out = v;
      return true;
    }
    case pcl::PCLPointField::UINT16: {
      uint16_t v;
      std::memcpy(&v, p, 2);
      out = v;
      return true;
    }
    case pcl::PCLPointField::INT32: {
      int32_t v;
      std::memcpy(&v, p, 4);
      out = v;
      return true;
    }
    case pcl::PCLPointField::UINT32: {
      uint32_t v;
      std::memcpy(&v, p, 4);
      out = v;
      return true;
    }
    case pcl::PCLPointField::FLOAT32: {
      float v;
      std::memcpy(&v, p, 4);
      out = v;
      return true;
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      out = v;
      return true;
    }
    default:
      return false;
  }
}

size_t scalar_size(uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 4;
  }
}

// PCL's reader trusts the header (garbage without one crashes it), so the header and the
// payload size are checked here first. Returns the point count, or an error.
Result<size_t> check_pcd_header(std::string_view bytes) {
  auto fail = [](const std::string& m) { return cloud_error("pcd", m); };
  std::vector<std::string> fields, sizes, types, counts;
  long long width = -1, height = 1, points = -1;
  std::string data;
  size_t pos = 0;
  while (data.empty()) {
    if (pos >= bytes.size()) return fail("not a PCD file (no DATA line in the header)");
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    std::string line(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    std::vector<std::string> values;
    for (std::string v; ls >> v;) values.push_back(v);
    auto number = [&](long long& out) {
      if (values.size() != 1) return false;
      char* end = nullptr;
      out = std::strtoll(values[0].c_str(), &end, 10);
      return *end == '\0' && out >= 0;
    };
    if (key == "VERSION" || key == "VIEWPOINT") continue;
    if (key == "FIELDS")
      fields = values;
    else if (key == "SIZE")
      sizes = values;
    else if (key == "TYPE")
      types = values;
    else if (key == "COUNT")
      counts = values;
    else if (key == "WIDTH") {
      if (!number(width)) return fail("bad WIDTH");
    } else if (key == "HEIGHT") {
      if (!number(height)) return fail("bad HEIGHT");
    } else if (key == "POINTS") {
      if (!number(points)) return fail("bad POINTS");
    } else if (key == "DATA") {
      data = values.empty() ? "?" : values[0];
    } else
      return fail("not a PCD file (unexpected header line '" + line.substr(0, 40) + "')");
  }
  if (fields.empty() || sizes.size() != fields.size() || types.size() != fields.size() ||
      (!counts.empty() && counts.size() != fields.size()))
    return fail("FIELDS, SIZE, TYPE and COUNT must list the same number of entries");
  if (width < 0) return fail("no WIDTH in the header");
  const long long n = points >= 0 ? points : width * height;
  if (n != width * height) return fail("POINTS differs from WIDTH x HEIGHT");
  size_t point_step = 0;
  for (size_t f = 0; f < fields.size(); ++f) {
    const long long size = std::atoll(sizes[f].c_str());
    const long long count = counts.empty() ? 1 : std::atoll(counts[f].c_str());
    if (size != 1 && size != 2 && size != 4 && size != 8)
      return fail("bad SIZE '" + sizes[f] + "'");
    if (count < 1 || count > 1 << 16) return fail("bad COUNT");
    point_step += static_cast<size_t>(size * count);
  }
  const size_t payload = bytes.size() - std::min(pos, bytes.size());
  const size_t needed = static_cast<size_t>(n) * point_step;
  if (data == "binary") {
    if (payload < needed) return fail("binary data is truncated");
  } else if (data == "binary_compressed") {
    if (n > 0) {
      if (payload < 8) return fail("compressed data is truncated");
      uint32_t compressed = 0, raw = 0;
      std::memcpy(&compressed, bytes.data() + pos, 4);
      std::memcpy(&raw, bytes.data() + pos + 4, 4);
      if (compressed > payload - 8) return fail("compressed data is truncated");
      if (raw != needed) return fail("compressed data does not match the point count");
    }
  } else if (data != "ascii") {
    return fail("unknown DATA '" + data + "' (ascii, binary or binary_compressed)");
  }
  return static_cast<size_t>(n);
}

Result<Points> read_pcd_file(const std::string& path) {
  auto bytes = read_file_bytes(path);
  if (!bytes) return bytes.error();
  auto count = check_pcd_header(*bytes);
  if (!count) return count.error();
  if (*count == 0) return Points{};
  // PCL reports problems on the console; we return them as errors instead.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PCLPointCloud2 cloud;
  pcl::PCDReader reader;
  if (reader.read(path, cloud) != 0)
    return cloud_error("pcd", "PCL could not read the file (not a valid PCD, or truncated)");
  const pcl::PCLPointField* fields[3] = {nullptr, nullptr, nullptr};
  for (const auto& f : cloud.fields)
    for (int a = 0; a < 3; ++a)
      if (f.name == std::string(1, char('x' + a))) fields[a] = &f;
  for (int a = 0; a < 3; ++a)
    if (!fields[a]) return cloud_error("pcd", std::string("no '") + char('x' + a) + "' field");
  const size_t n = size_t(cloud.width) * cloud.height;
  for (int a = 0; a < 3; ++a)
    if (fields[a]->offset + scalar_size(fields[a]->datatype) > cloud.point_step)
      return cloud_error("pcd", "field layout exceeds the point size");
  if (cloud.data.size() < n * cloud.point_step) return cloud_error("pcd", "data is truncated");
  Points points;
  points.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    const uint8_t* base = cloud.data.data() + i * cloud.point_step;
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a)
      if (!read_scalar(base + fields[a]->offset, fields[a]->datatype, p[a]))
        return cloud_error("pcd", "unsupported coordinate type");
    if (p.allFinite()) points.push_back(p);
  }
  return points;
}

// PCL reads PCD only from files, so uploaded bytes go through a private temporary file: an
// unnamed one (O_TMPFILE, read through /proc/self/fd) where the file system allows, which
// vanishes with its descriptor even if the process dies mid-parse; else a named one removed on
// every way out of this function, a throw from the reader (PCL, bad_alloc) included.
Result<Points> read_pcd_bytes(std::string_view bytes) {
  const char* dir_env = std::getenv("TMPDIR");
  const std::string dir = dir_env && *dir_env ? dir_env : "/tmp";
  std::string path;
  int fd = ::open(dir.c_str(), O_TMPFILE | O_RDWR | O_CLOEXEC, 0600);
  if (fd >= 0) {
    path = "/proc/self/fd/" + std::to_string(fd);
  } else {
    path = dir + "/mpbench-cloud-XXXXXX";
    fd = ::mkstemp(path.data());
    if (fd < 0)
      return Error{"io", std::string("cannot create a temporary file: ") + std::strerror(errno)};
  }
  const bool named = path.rfind("/proc/", 0) != 0;
  struct Cleanup {
    int fd;
    const std::string& path;
    bool named;
    ~Cleanup() {
      ::close(fd);
      if (named) std::remove(path.c_str());
    }
  } cleanup{fd, path, named};
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t w = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (w <= 0) break;
    written += static_cast<size_t>(w);
  }
  if (written != bytes.size()) return Error{"io", "cannot write a temporary file"};
  return read_pcd_file(path);
}

// ---- PLY -------------------------------------------------------------------------------------

enum class PlyFormat { ascii, little, big };

struct PlyProperty {
  std::string name;
  std::string type;       // scalar type, or the item type of a list
  std::string list_size;  // non-empty for list properties: the count's type
};

struct PlyElement {
  std::string name;
  size_t count = 0;
  std::vector<PlyProperty> properties;
};

size_t ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32")
    return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// Decodes one binary PLY scalar.
double ply_binary_value(const char* p, const std::string& t, bool swap) {
  uint8_t raw[8];
  const size_t n = ply_type_size(t);
  std::memcpy(raw, p, n);
  if (swap) std::reverse(raw, raw + n);
  auto as = [&](auto v) {
    std::memcpy(&v, raw, sizeof(v));
    return static_cast<double>(v);
  };
  if (t == "char" || t == "int8") return as(int8_t{});
  if (t == "uchar" || t == "uint8") return as(uint8_t{});
  if (t == "short" || t == "int16") return as(int16_t{});
  if (t == "ushort" || t == "uint16") return as(uint16_t{});
  if (t == "int" || t == "int32") return as(int32_t{});
  if (t == "uint" || t == "uint32") return as(uint32_t{});
  if (t == "float" || t == "float32") return as(float{});
  return as(double{});
}

Result<Points> read_ply(std::string_view bytes) {
  auto fail = [](const std::string& m) { return cloud_error("ply", m); };
  const size_t header_end = bytes.find("end_header");
  if (bytes.substr(0, 3) != "ply" || header_end == std::string_view::npos)
    return fail("not a PLY file (no 'ply' magic or 'end_header')");
  size_t body = bytes.find('\n', header_end);
  if (body == std::string_view::npos) return fail("header is not terminated by a newline");
  ++body;

  std::istringstream header{std::string(bytes.substr(0, header_end))};
  std::string line;
  std::optional<PlyFormat> format;
  std::vector<PlyElement> elements;
  std::getline(header, line);  // "ply"
  while (std::getline(header, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word.empty() || word == "comment" || word == "obj_info") continue;
    if (word == "format") {
      std::string f;
      ls >> f;
      if (f == "ascii")
        format = PlyFormat::ascii;
      else if (f == "binary_little_endian")
        format = PlyFormat::little;
      else if (f == "binary_big_endian")
        format = PlyFormat::big;
      else
        return fail("unknown format '" + f + "'");
    } else if (word == "element") {
      PlyElement e;
      long long count = -1;
      ls >> e.name >> count;
      if (!ls || count < 0) return fail("bad element line '" + line + "'");
      e.count = static_cast<size_t>(count);
      elements.push_back(e);
    } else if (word == "property") {
      if (elements.empty()) return fail("property before any element");
      PlyProperty p;
      ls >> p.type;
      if (p.type == "list") ls >> p.list_size >> p.type;
      ls >> p.name;
      if (!ls || ply_type_size(p.type) == 0 ||
          (!p.list_size.empty() && ply_type_size(p.list_size) == 0))
        return fail("bad property line '" + line + "'");
      elements.back().properties.push_back(p);
    } else {
      return fail("unexpected header line '" + line + "'");
    }
  }
  if (!format) return fail("no format line");

  Points points;
  const bool swap = (*format == PlyFormat::big) != (std::endian::native == std::endian::big);
  size_t pos = body;
  // ASCII bodies are read token by token; binary bodies field by field, lists included, so the
  // elements before "vertex" (rare, but legal) can be skipped.
  std::istringstream text{*format == PlyFormat::ascii ? std::string(bytes.substr(body)) : ""};
  for (const auto& e : elements) {
    const bool is_vertex = e.name == "vertex";
    int axis_of[64];
    std::fill(std::begin(axis_of), std::end(axis_of), -1);
    if (e.properties.size() > 64) return fail("too many properties");
    int found = 0;
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const auto& name = e.properties[k].name;
      if (name.size() == 1 && name[0] >= 'x' && name[0] <= 'z' &&
          e.properties[k].list_size.empty()) {
        axis_of[k] = name[0] - 'x';
        ++found;
      }
    }
    if (is_vertex && found != 3) return fail("vertex element lacks x, y and z properties");
    if (is_vertex) points.reserve(std::min<size_t>(e.count, bytes.size() / 3 + 1));
    for (size_t i = 0; i < e.count; ++i) {
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const auto& prop = e.properties[k];
        size_t items = 1;
        if (!prop.list_size.empty()) {
          double n = 0;
          if (*format == PlyFormat::ascii) {
            if (!(text >> n)) return fail("truncated list in element '" + e.name + "'");
          } else {
            const size_t s = ply_type_size(prop.list_size);
            if (bytes.size() - pos < s) return fail("truncated data in element '" + e.name + "'");
            n = ply_binary_value(bytes.data() + pos, prop.list_size, swap);
            pos += s;
          }
          if (n < 0 || n > 1e6) return fail("bad list length in element '" + e.name + "'");
          items = static_cast<size_t>(n);
        }
        for (size_t item = 0; item < items; ++item) {
          double v = 0;
          if (*format == PlyFormat::ascii) {
            std::string token;
            if (!(text >> token)) return fail("truncated data in element '" + e.name + "'");
            char* end = nullptr;
            v = std::strtod(token.c_str(), &end);
            if (*end != '\0') return fail("'" + token + "' is not a number");
          } else {
            const size_t s = ply_type_size(prop.type);
            if (bytes.size() - pos < s) return fail("truncated data in element '" + e.name + "'");
            v = ply_binary_value(bytes.data() + pos, prop.type, swap);
            pos += s;
          }
          if (axis_of[k] >= 0) p[axis_of[k]] = v;
        }
      }
      if (is_vertex && p.allFinite()) points.push_back(p);
    }
    if (is_vertex) return points;  // nothing after the vertices is needed
  }
  return fail("no vertex element");
}

// ---- XYZ -------------------------------------------------------------------------------------

Result<Points> read_xyz(std::string_view bytes) {
  Points points;
  size_t line_no = 0, pos = 0;
  std::string line;
  while (pos < bytes.size()) {
    size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) eol = bytes.size();
    line.assign(bytes.substr(pos, eol - pos));
    pos = eol + 1;
    ++line_no;
    if (const size_t hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::replace(line.begin(), line.end(), ',', ' ');
    const char* s = line.c_str();
    while (std::isspace(static_cast<unsigned char>(*s))) ++s;
    if (*s == '\0') continue;
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) {
      char* end = nullptr;
      p[a] = std::strtod(s, &end);
      if (end == s || (*end != '\0' && !std::isspace(static_cast<unsigned char>(*end))))
        return cloud_error("xyz",
                           "line " + std::to_string(line_no) + ": expected three numbers 'x y z'");
      s = end;
    }
    if (p.allFinite()) points.push_back(p);
  }
  return points;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

Result<std::vector<Eigen::Vector3d>> read_cloud_bytes(std::string_view bytes,
                                                      const std::string& format) {
  const std::string f = lower(format);
  if (f == "pcd") return read_pcd_bytes(bytes);
  if (f == "ply") return read_ply(bytes);
  if (f == "xyz") return read_xyz(bytes);
  if (f == "las") {
    auto las = read_las(bytes);
    if (!las) return las.error();
    return std::move(las->points);
  }
  return invalid_argument("unknown cloud format '" + format + "' (known: pcd, ply, xyz, las)");
}

Result<std::string> cloud_format_from_path(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : lower(path.substr(dot + 1));
  if (ext == "pcd" || ext == "ply" || ext == "xyz" || ext == "las") return ext;
  if (ext == "laz")
    return invalid_argument("'" + path +
                            "': LAZ (LASzip-compressed LAS) is not supported; decompress it to "
                            ".las first");
  return invalid_argument("'" + path +
                          "': unknown point-cloud extension (use .pcd, .ply, .xyz or .las)");
}

Result<Environment> environment_from_points(std::vector<Eigen::Vector3d> points,
                                            const std::optional<Eigen::AlignedBox3d>& crop,
                                            double min_extent, nlohmann::json source_params) {
  if (points.empty()) return invalid_argument("the point cloud is empty (no finite points)");
  const size_t total = points.size();
  Eigen::AlignedBox3d box;
  if (crop) {
    if (!crop->min().allFinite() || !crop->max().allFinite() ||
        (crop->min().array() >= crop->max().array()).any())
      return invalid_argument("crop box must have min < max on every axis");
    box = *crop;
    std::erase_if(points, [&](const Eigen::Vector3d& p) { return !box.contains(p); });
    if (points.empty()) {
      std::ostringstream m;
      m << "crop box [" << box.min().transpose() << "] - [" << box.max().transpose()
        << "] contains none of the " << total << " points";
      return invalid_argument(m.str());
    }
  } else {
    for (const auto& p : points) box.extend(p);
  }
  Environment env;
  env.origin = box.min();
  env.size = box.sizes().cwiseMax(Eigen::Vector3d::Constant(min_extent));
  env.record.kind = "real";
  env.record.params = std::move(source_params);
  if (!env.record.params.is_object()) env.record.params = nlohmann::json::object();
  env.record.params["points"] = points.size();
  env.record.params["crop"] =
      crop ? nlohmann::json{crop->min().x(), crop->min().y(), crop->min().z(),
                            crop->max().x(), crop->max().y(), crop->max().z()}
           : nlohmann::json(nullptr);
  env.source = PointSet{std::move(points)};
  return env;
}

Result<Environment> environment_from_cloud_file(const std::string& path,
                                                const std::optional<Eigen::AlignedBox3d>& crop,
                                                double resolution_hint) {
  auto format = cloud_format_from_path(path);
  if (!format) return format.error();
  Result<Points> points = Points{};
  if (*format == "pcd") {
    if (::access(path.c_str(), R_OK) != 0)
      return Error{"io", "cannot open '" + path + "': " + std::strerror(errno)};
    points = read_pcd_file(path);
  } else {
    auto bytes = read_file_bytes(path);
    if (!bytes) return bytes.error();
    points = read_cloud_bytes(*bytes, *format);
  }
  if (!points) return Error{points.error().code, path + ": " + points.error().message};
  const size_t slash = path.find_last_of('/');
  auto env = environment_from_points(
      std::move(*points), crop, resolution_hint,
      {{"source", path.substr(slash == std::string::npos ? 0 : slash + 1)}});
  if (!env) return Error{env.error().code, path + ": " + env.error().message};
  return env;
}

Result<Environment> environment_from_cloud_bytes(std::string_view bytes, const std::string& format,
                                                 const std::optional<Eigen::AlignedBox3d>& crop) {
  auto points = read_cloud_bytes(bytes, format);
  if (!points) return points.error();
  return environment_from_points(std::move(*points), crop, 0.1,
                                 {{"source", "upload." + lower(format)}});
}

}  // namespace mpb
