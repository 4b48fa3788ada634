#pragma once
// OctoMap occupancy octrees (Hornung et al. 2013) read through liboctomap: `.bt` (binary:
// two bits per child, free / occupied / inner / unknown) and `.ot` (full node data: log-odds
// per node; OcTree, ColorOcTree and OcTreeStamped). Occupied leaves become boxes at their own
// size (a pruned leaf of 8 x 8 x 8 finest voxels is one box), free leaves the known-free space;
// space the tree has no node for is unknown.
//
// liboctomap reads the tree recursively and trusts the stream: a truncated or crafted file
// makes it recurse past the tree depth on uninitialised bytes. So the header is parsed and the
// whole node structure walked here first (depth <= 16, every node inside the bytes); only a
// file that passes is handed to the library.
#include <cstdint>
#include <string>
#include <string_view>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/map/box_set.hpp"

namespace mpb {

struct OctomapScan {
  std::string tree_type;       // "OcTree", "ColorOcTree", "OcTreeStamped"
  double resolution = 0;       // m, the finest leaf
  BoxSet boxes;                // occupied and known-free leaves, in the map's frame
  Eigen::AlignedBox3d bounds;  // of every leaf, occupied or free (the mapped space)
  uint64_t nodes = 0;
  double occupied_m3 = 0, free_m3 = 0;  // summed leaf volumes
};

struct OctomapReadOptions {
  // Leaves (boxes) kept and the finest leaf: refused beyond the admission limits
  // max_cloud_points and min_resolution.
  uint64_t max_leaves = AdmissionLimits{}.max_cloud_points;
  double min_resolution = AdmissionLimits{}.min_resolution;  // m
};

// `format` is "bt" or "ot".
Result<OctomapScan> read_octomap(std::string_view bytes, const std::string& format,
                                 const OctomapReadOptions& options = {});

}  // namespace mpb
