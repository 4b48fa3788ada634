#pragma once
// The .mpmap file format (version 1), all integers little-endian:
//   "MPBMAP\r\n" (8 bytes: the \r\n catches text-mode mangling)
//   u32 version = 1
//   i32 nx, ny, nz;  f64 resolution;  f64 origin x, y, z
//   u32 n, then n bytes: the MapRecord as compact JSON (keys sorted, so deterministic)
//   u64 cells (= nx ny nz), u32 m, then m bytes: zlib (level 6) of the occupancy bit-packed
//       8 cells per byte in linear-index order, least significant bit first
//   u32 CRC-32 of every byte before it
// The same map always encodes to the same bytes. Decoding checks every length against the
// bytes present and admits the grid (AdmissionLimits) before allocating it, so truncated,
// garbage or lying input is an error, never a crash or a giant allocation.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/map/map_record.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

inline constexpr uint32_t kMpmapVersion = 1;

std::string encode_mpmap(const VoxelMap& map);
Result<VoxelMap> decode_mpmap(std::string_view bytes, const AdmissionLimits& limits = {});

// Atomic: writes a temporary file beside `path`, then renames it over `path`.
Status save_mpmap(const VoxelMap& map, const std::string& path);
Result<VoxelMap> load_mpmap(const std::string& path, const AdmissionLimits& limits = {});

// Occupied voxel centres as a binary PCD (FIELDS x y z, double, so a centre survives exactly),
// written atomically. Importing it back without a crop gives the same cells (docs/maps.md).
std::string encode_pcd(const VoxelMap& map);
Status export_pcd(const VoxelMap& map, const std::string& path);

// Record <-> JSON, as stored in the file: {"kind","params","seed","fixed_problem"}.
nlohmann::json record_to_json(const MapRecord& record);
Result<MapRecord> record_from_json(const nlohmann::json& j);

// Whole-file helpers shared by the loaders of this area. A file (or pipe, or device) longer
// than `max_bytes` is an error with code "limit_exceeded", found before it is read whole.
Result<std::string> read_file_bytes(const std::string& path,
                                    uint64_t max_bytes = AdmissionLimits{}.max_file_bytes);
Status write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace mpb
