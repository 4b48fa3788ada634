#include "mpbench/experiment/real_map_set.hpp"

#include <cmath>
#include <set>

#include "mpbench/core/hash.hpp"
#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

const std::set<std::string> kRealKeys = {"kind",         "count",   "source",
                                         "size",         "yaw",     "min_density",
                                         "drop_classes", "unknown", "max_attempts"};

}  // namespace

uint64_t real_crop_seed(uint64_t map_seed) {
  return derive_seed(map_seed, 13);
}

ScanOptions RealSetSpec::scan_options() const {
  ScanOptions o;
  o.drop_classes = drop_classes;
  o.unknown_is_occupied = unknown_is_occupied;
  return o;
}

std::string RealSetSpec::source_label() const {
  return source_file.empty() ? "map " + std::to_string(source_map_id) : source_file;
}

std::optional<std::string> parse_real_set(const json& j, const std::string& where,
                                          RealSetSpec& out) {
  for (const auto& [key, value] : j.items()) {
    (void)value;
    if (!kRealKeys.count(key))
      return where + "unknown key '" + key +
             "' for kind 'real' (known: count, source, size, yaw, min_density, drop_classes, "
             "unknown, max_attempts)";
  }
  if (!j.contains("source"))
    return where + "'source' is required: a scan file or the id of a stored map";
  const json& source = j["source"];
  if (source.is_string()) {
    out.source_file = source.get<std::string>();
    if (out.source_file.empty()) return where + "'source' must not be empty";
    auto format = scan_format_from_path(out.source_file);
    if (!format) return where + "'source': " + format.error().message;
  } else if (source.is_number_integer() && source.get<int64_t>() >= 1) {
    out.source_map_id = source.get<int64_t>();
  } else {
    return where + "'source' must be a scan file name or a positive map id, got " + source.dump();
  }
  if (j.contains("size")) {
    const json& s = j["size"];
    if (!s.is_array() || s.size() != 3) return where + "'size' must be [sx, sy, sz] in metres";
    for (int a = 0; a < 3; ++a) {
      if (!s[a].is_number() || !std::isfinite(s[a].get<double>()) || s[a].get<double>() < 1 ||
          s[a].get<double>() > 200)
        return where + "'size' entries must be numbers in [1, 200] m, got " + s.dump();
      out.size[a] = s[a].get<double>();
    }
  }
  if (j.contains("yaw")) {
    if (!j["yaw"].is_boolean()) return where + "'yaw' must be true or false";
    out.yaw = j["yaw"].get<bool>();
  }
  if (j.contains("min_density")) {
    const json& d = j["min_density"];
    if (!d.is_number() || d.get<double>() < 0 || d.get<double>() > 1)
      return where + "'min_density' must be a number in [0, 1], got " + d.dump();
    out.min_density = d.get<double>();
  }
  if (j.contains("drop_classes")) {
    const json& c = j["drop_classes"];
    if (!c.is_array()) return where + "'drop_classes' must be an array of LAS class codes";
    for (const auto& v : c) {
      if (!v.is_number_integer() || v.get<int>() < 0 || v.get<int>() > 255)
        return where + "'drop_classes' entries must be integers in [0, 255], got " + v.dump();
      out.drop_classes.push_back(v.get<int>());
    }
  }
  if (j.contains("unknown")) {
    const json& u = j["unknown"];
    if (u != "free" && u != "occupied")
      return where + "'unknown' must be \"free\" or \"occupied\", got " + u.dump();
    out.unknown_is_occupied = u == "occupied";
  }
  if (j.contains("max_attempts")) {
    const json& m = j["max_attempts"];
    if (!m.is_number_integer() || m.get<int64_t>() < 1 || m.get<int64_t>() > 10000)
      return where + "'max_attempts' must be an integer in [1, 10000], got " + m.dump();
    out.max_attempts = m.get<int>();
  }
  return std::nullopt;
}

json to_json(const RealSetSpec& set) {
  json j{{"size", {set.size.x(), set.size.y(), set.size.z()}},
         {"yaw", set.yaw},
         {"min_density", set.min_density},
         {"drop_classes", set.drop_classes},
         {"unknown", set.unknown_is_occupied ? "occupied" : "free"},
         {"max_attempts", set.max_attempts}};
  if (set.source_file.empty())
    j["source"] = set.source_map_id;
  else
    j["source"] = set.source_file;
  return j;
}

Result<Scan> scan_from_stored(const StoredScanSource& stored, const ScanOptions& options) {
  if (!stored.cloud.empty())
    return read_scan(stored.cloud, stored.cloud_format, stored.name, options);
  // No cloud (a generated or cropped map): every occupied voxel is a solid box.
  const VoxelMap& v = stored.voxels;
  if (v.occupied_count() == 0) return invalid_argument(stored.name + " has no occupied cells");
  Scan scan;
  scan.name = stored.name;
  scan.format = "mpmap";
  scan.content_id = hex16(fnv1a64(
      std::string_view(reinterpret_cast<const char*>(v.occupancy().data()), v.occupancy().size())));
  BoxSet boxes;
  const Eigen::Vector3d cell = Eigen::Vector3d::Constant(v.resolution());
  for (size_t k = 0; k < v.cell_count(); ++k) {
    if (!v.occupied(k)) continue;
    const Eigen::Vector3d lo = v.origin() + v.unlinear(k).cast<double>() * v.resolution();
    boxes.occupied.emplace_back(lo, lo + cell);
  }
  scan.bounds = Eigen::AlignedBox3d(v.origin(), v.origin() + v.size());
  scan.info = {{"voxels", boxes.occupied.size()}, {"voxel_resolution", v.resolution()}};
  scan.geometry = std::move(boxes);
  return scan;
}

Result<std::shared_ptr<const Scan>> ScanCache::get(const std::string& key, const Loader& load) {
  std::lock_guard lock(mutex_);
  auto it = entries_.find(key);
  if (it != entries_.end()) {
    it->second.used = ++clock_;
    return it->second.scan;
  }
  auto loaded = load();
  if (!loaded) return loaded.error();
  while (entries_.size() >= capacity_) {
    auto oldest = entries_.begin();
    for (auto e = entries_.begin(); e != entries_.end(); ++e)
      if (e->second.used < oldest->second.used) oldest = e;
    entries_.erase(oldest);  // a map still being cut keeps its own shared_ptr
  }
  auto scan = std::make_shared<const Scan>(std::move(*loaded));
  entries_[key] = {scan, ++clock_};
  return scan;
}

}  // namespace mpb
