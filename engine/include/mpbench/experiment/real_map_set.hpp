#pragma once
// Map sets of kind "real" in experiment specs: N crops of one scan (real_crops.hpp).
//   {"kind": "real", "source": "scans/forest.las", "count": 600, "size": [20, 10, 5],
//    "yaw": true, "min_density": 0.01, "drop_classes": [7, 18]}
// "source" is a scan file (.pcd .ply .xyz .las .bt .ot) or the integer id of a map in the
// results database (its uploaded cloud, or its voxels when it has none).
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "mpbench/core/result.hpp"
#include "mpbench/map/real_crops.hpp"
#include "mpbench/map/scan.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

struct RealSetSpec {
  std::string source_file;  // one of these two
  int64_t source_map_id = 0;
  Eigen::Vector3d size{20, 10, 5};
  bool yaw = false;
  double min_density = 0.01;
  std::vector<int> drop_classes;     // LAS sources
  bool unknown_is_occupied = false;  // OctoMap sources
  int max_attempts = 200;

  ScanOptions scan_options() const;
  std::string source_label() const;  // the file, or "map 12"
};

// The seed of a real set's crop draws from its map's seed (map_seed in map_instance.hpp).
uint64_t real_crop_seed(uint64_t map_seed);

// The set's keys besides "kind" and "count"; an error names the key.
std::optional<std::string> parse_real_set(const nlohmann::json& j, const std::string& where,
                                          RealSetSpec& out);
nlohmann::json to_json(const RealSetSpec& set);  // every key, defaults filled in

// A stored map as a crop source: its uploaded cloud, or its occupied voxels as boxes.
struct StoredScanSource {
  std::string cloud;         // file bytes; empty when the map has none
  std::string cloud_format;  // pcd, ply, xyz, las, bt, ot
  std::string name;
  VoxelMap voxels;
};
Result<Scan> scan_from_stored(const StoredScanSource& stored, const ScanOptions& options);

// Scans read once per run and shared by the maps cut from them (a paper-scale set is 600 crops
// of one file). Thread-safe; keeps the few most recently used scans.
class ScanCache {
 public:
  using Loader = std::function<Result<Scan>()>;
  explicit ScanCache(size_t capacity = 4) : capacity_(capacity) {}
  Result<std::shared_ptr<const Scan>> get(const std::string& key, const Loader& load);

 private:
  struct Entry {
    std::shared_ptr<const Scan> scan;
    uint64_t used = 0;
  };
  size_t capacity_;
  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
  uint64_t clock_ = 0;
};

}  // namespace mpb
