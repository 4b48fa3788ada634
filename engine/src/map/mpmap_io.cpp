#include "mpbench/map/mpmap_io.hpp"

#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace mpb {
namespace {

constexpr char kMagic[8] = {'M', 'P', 'B', 'M', 'A', 'P', '\r', '\n'};
// zlib's deflate expands at most ~1032:1 (a run of one byte); a larger claim is a lie.
constexpr uint64_t kMaxDeflateRatio = 1100;

Error parse_error(const std::string& message) {
  return {"parse", "mpmap: " + message};
}

template <typename T>
void put(std::string& out, T value) {
  // Little-endian on every host: write byte by byte from the integer representation.
  uint8_t bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes, bytes + sizeof(T));
  out.append(reinterpret_cast<const char*>(bytes), sizeof(T));
}

// Reads fixed-size fields from a byte range, failing once past the end.
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  bool get(T& value) {
    if (bytes_.size() - pos_ < sizeof(T)) return false;
    uint8_t raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(T));
    std::memcpy(&value, raw, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool take(size_t n, std::string_view& out) {
    if (bytes_.size() - pos_ < n) return false;
    out = bytes_.substr(pos_, n);
    pos_ += n;
    return true;
  }
  size_t pos() const { return pos_; }

 private:
  std::string_view bytes_;
  size_t pos_ = 0;
};

nlohmann::json vec_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

bool vec_from_json(const nlohmann::json& j, Eigen::Vector3d& v) {
  if (!j.is_array() || j.size() != 3) return false;
  for (int a = 0; a < 3; ++a) {
    if (!j[a].is_number()) return false;
    v[a] = j[a].get<double>();
  }
  return v.allFinite();
}

}  // namespace

nlohmann::json record_to_json(const MapRecord& record) {
  nlohmann::json j{{"kind", record.kind}, {"params", record.params}, {"seed", record.seed}};
  if (record.fixed_problem)
    j["fixed_problem"] = {{"start", vec_json(record.fixed_problem->start)},
                          {"goal", vec_json(record.fixed_problem->goal)}};
  else
    j["fixed_problem"] = nullptr;
  return j;
}

Result<MapRecord> record_from_json(const nlohmann::json& j) {
  if (!j.is_object()) return parse_error("record is not a JSON object");
  MapRecord r;
  if (!j.contains("kind") || !j["kind"].is_string()) return parse_error("record has no kind");
  r.kind = j["kind"].get<std::string>();
  if (j.contains("params")) {
    if (!j["params"].is_object()) return parse_error("record params is not an object");
    r.params = j["params"];
  }
  if (j.contains("seed")) {
    if (!j["seed"].is_number_unsigned())
      return parse_error("record seed is not an unsigned integer");
    r.seed = j["seed"].get<uint64_t>();
  }
  if (j.contains("fixed_problem") && !j["fixed_problem"].is_null()) {
    const auto& fp = j["fixed_problem"];
    Problem p;
    if (!fp.is_object() || !fp.contains("start") || !fp.contains("goal") ||
        !vec_from_json(fp["start"], p.start) || !vec_from_json(fp["goal"], p.goal))
      return parse_error("record fixed_problem must be {\"start\":[x,y,z],\"goal\":[x,y,z]}");
    r.fixed_problem = p;
  }
  return r;
}

std::string encode_mpmap(const VoxelMap& map) {
  std::string out(kMagic, sizeof(kMagic));
  put<uint32_t>(out, kMpmapVersion);
  for (int a = 0; a < 3; ++a) put<int32_t>(out, map.dims()[a]);
  put<double>(out, map.resolution());
  for (int a = 0; a < 3; ++a) put<double>(out, map.origin()[a]);
  const std::string record = record_to_json(map.record).dump();
  put<uint32_t>(out, static_cast<uint32_t>(record.size()));
  out += record;

  const auto& occ = map.occupancy();
  std::string packed((occ.size() + 7) / 8, '\0');
  for (size_t k = 0; k < occ.size(); ++k)
    if (occ[k]) packed[k >> 3] = static_cast<char>(packed[k >> 3] | (1u << (k & 7)));
  uLongf compressed_size = compressBound(static_cast<uLong>(packed.size()));
  std::string compressed(compressed_size, '\0');
  compress2(reinterpret_cast<Bytef*>(compressed.data()), &compressed_size,
            reinterpret_cast<const Bytef*>(packed.data()), static_cast<uLong>(packed.size()), 6);
  compressed.resize(compressed_size);
  put<uint64_t>(out, static_cast<uint64_t>(occ.size()));
  put<uint32_t>(out, static_cast<uint32_t>(compressed.size()));
  out += compressed;
  const uLong crc =
      crc32(0L, reinterpret_cast<const Bytef*>(out.data()), static_cast<uInt>(out.size()));
  put<uint32_t>(out, static_cast<uint32_t>(crc));
  return out;
}

Result<VoxelMap> decode_mpmap(std::string_view bytes, const AdmissionLimits& limits) {
  if (bytes.size() < sizeof(kMagic) || std::memcmp(bytes.data(), kMagic, sizeof(kMagic)) != 0)
    return parse_error("not an .mpmap file (bad magic)");
  Reader in(bytes.substr(sizeof(kMagic)));
  uint32_t version = 0;
  if (!in.get(version)) return parse_error("truncated header");
  if (version != kMpmapVersion)
    return parse_error("unsupported version " + std::to_string(version) + " (this build reads " +
                       std::to_string(kMpmapVersion) + ")");
  Eigen::Vector3i dims;
  double resolution = 0;
  Eigen::Vector3d origin;
  for (int a = 0; a < 3; ++a)
    if (!in.get(dims[a])) return parse_error("truncated header");
  if (!in.get(resolution)) return parse_error("truncated header");
  for (int a = 0; a < 3; ++a)
    if (!in.get(origin[a])) return parse_error("truncated header");
  if ((dims.array() <= 0).any()) return parse_error("dims must be positive");
  if (!std::isfinite(resolution) || resolution <= 0)
    return parse_error("resolution must be positive and finite");
  if (!origin.allFinite()) return parse_error("origin must be finite");
  if (auto admitted = admit_grid("mpmap: grid", origin, dims, resolution, limits); !admitted)
    return admitted.error();
  const uint64_t cells = grid_cells(dims);
  if (cells > kMaxVoxelMapCells)
    return parse_error("grid of " + std::to_string(cells) + " cells is too large");

  uint32_t record_size = 0;
  std::string_view record_text;
  if (!in.get(record_size) || !in.take(record_size, record_text))
    return parse_error("truncated record");
  const nlohmann::json record_json = nlohmann::json::parse(record_text, nullptr, false);
  if (record_json.is_discarded()) return parse_error("record is not valid JSON");
  auto record = record_from_json(record_json);
  if (!record) return record.error();

  uint64_t stored_cells = 0;
  uint32_t compressed_size = 0;
  std::string_view compressed;
  if (!in.get(stored_cells) || !in.get(compressed_size) || !in.take(compressed_size, compressed))
    return parse_error("truncated occupancy");
  if (stored_cells != cells) return parse_error("cell count does not match dims");
  const size_t body = sizeof(kMagic) + in.pos();
  uint32_t stored_crc = 0;
  if (!in.get(stored_crc)) return parse_error("truncated checksum");
  if (sizeof(kMagic) + in.pos() != bytes.size()) return parse_error("trailing bytes after the map");
  const uLong crc =
      crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(body));
  if (static_cast<uint32_t>(crc) != stored_crc)
    return parse_error("checksum mismatch (corrupted file)");
  if ((cells + 7) / 8 > kMaxDeflateRatio * compressed_size + 64)
    return parse_error("occupancy of " + std::to_string(compressed_size) +
                       " compressed bytes cannot hold " + std::to_string(cells) + " cells");

  std::string packed((cells + 7) / 8, '\0');
  uLongf packed_size = static_cast<uLongf>(packed.size());
  const int rc = uncompress(reinterpret_cast<Bytef*>(packed.data()), &packed_size,
                            reinterpret_cast<const Bytef*>(compressed.data()),
                            static_cast<uLong>(compressed.size()));
  if (rc != Z_OK || packed_size != packed.size())
    return parse_error("occupancy does not decompress to the grid size");

  VoxelMap map(origin, resolution, dims);
  auto& occ = map.occupancy();
  for (size_t k = 0; k < occ.size(); ++k)
    occ[k] = (static_cast<uint8_t>(packed[k >> 3]) >> (k & 7)) & 1u;
  map.record = std::move(*record);
  return map;
}

Result<std::string> read_file_bytes(const std::string& path, uint64_t max_bytes) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return Error{"io", "cannot open '" + path + "': " + std::strerror(errno)};
  // Read in chunks and stop past the limit: the size a file reports cannot be trusted for
  // pipes and devices (/dev/zero reports 0 and never ends).
  std::string out;
  constexpr size_t kChunk = size_t{1} << 20;
  std::string chunk(kChunk, '\0');
  while (file) {
    file.read(chunk.data(), static_cast<std::streamsize>(kChunk));
    const size_t got = static_cast<size_t>(file.gcount());
    if (out.size() + got > max_bytes)
      return limit_error("'" + path + "': file size (bytes)", "max_file_bytes",
                         static_cast<double>(out.size() + got), static_cast<double>(max_bytes));
    out.append(chunk.data(), got);
  }
  if (file.bad()) return Error{"io", "cannot read '" + path + "'"};
  return out;
}

Status write_file_atomic(const std::string& path, std::string_view bytes) {
  // The temporary name is unique per process and call, so concurrent writers (threads of one
  // server, or several processes) never share one.
  static std::atomic<uint64_t> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    if (!file) return Error{"io", "cannot create '" + tmp + "': " + std::strerror(errno)};
    file.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    file.flush();
    if (!file) {
      file.close();
      std::remove(tmp.c_str());
      return Error{"io", "cannot write '" + tmp + "'"};
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    return Error{"io", "cannot rename '" + tmp + "' to '" + path + "': " + why};
  }
  return Ok{};
}

Status save_mpmap(const VoxelMap& map, const std::string& path) {
  return write_file_atomic(path, encode_mpmap(map));
}

Result<VoxelMap> load_mpmap(const std::string& path, const AdmissionLimits& limits) {
  auto bytes = read_file_bytes(path, limits.max_file_bytes);
  if (!bytes) return bytes.error();
  auto map = decode_mpmap(*bytes, limits);
  if (!map) return Error{map.error().code, path + ": " + map.error().message};
  return map;
}

std::string encode_pcd(const VoxelMap& map) {
  const size_t n = map.occupied_count();
  std::string out =
      "# .PCD v0.7 - occupied voxel centres exported by mpbench\n"
      "VERSION 0.7\nFIELDS x y z\nSIZE 8 8 8\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH " +
      std::to_string(n) + "\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + std::to_string(n) +
      "\nDATA binary\n";
  out.reserve(out.size() + n * 3 * sizeof(double));
  for (size_t k = 0; k < map.cell_count(); ++k) {
    if (!map.occupied(k)) continue;
    const Eigen::Vector3d c = map.to_center(map.unlinear(k));
    for (int a = 0; a < 3; ++a) put<double>(out, c[a]);  // PCD binary is little-endian
  }
  return out;
}

Status export_pcd(const VoxelMap& map, const std::string& path) {
  return write_file_atomic(path, encode_pcd(map));
}

}  // namespace mpb
