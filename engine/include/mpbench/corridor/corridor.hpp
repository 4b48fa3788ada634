#pragma once
// Safe flight corridor (paper, section IV-A; Liu et al. 2017): an ordered sequence of
// overlapping convex polytopes in free space that covers a front-end path.
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/corridor/polytope.hpp"
#include "mpbench/map/body_clearance.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

struct Corridor {
  std::vector<Polytope> polytopes;    // polytopes[i] contains path segment i (after merging)
  std::vector<Eigen::Vector3d> path;  // the (possibly simplified) path the corridor covers
  // m; with a BodyClearance, the least distance any polytope keeps from an obstacle box or a
  // face the body treats as an obstacle (BodyClearance::faces): the robot radius plus the margin,
  // unless the path itself came closer (0 without one).
  double body_clearance = 0;
};

}  // namespace mpb

namespace mpb {

struct CorridorOptions {
  double box_margin = 1.0;     // m; each polytope is clipped to the segment's box grown by this
  double obstacle_radius = 0;  // m; obstacle points are treated as balls of this radius
  // m; longer segments are split into equal parts so the local box (and the number of obstacle
  // points each decomposition scans) stays small. One polytope, hence one back-end piece, each.
  double max_segment_length = 2.5;
  // m; a path point closer than this to the straight line joining its kept neighbours is
  // dropped when that line is collision-free: JPS emits long runs of collinear cells.
  double merge_tolerance = 0.05;
  // Also drop points that are not collinear whenever the chord that skips them is collision-free
  // (line-of-sight shortcutting): grid paths zig-zag, and every extra polytope is an extra
  // back-end piece. The chord is checked cell by cell on the inflated map.
  bool shortcut = true;
  // m; with a BodyClearance, polytopes keep radius + this from the obstacle boxes, so that a
  // back-end which accepts an excursion of up to this much (gcopter's corridor_tolerance,
  // 1 cm) still keeps the robot radius. Shortcuts must keep as much.
  double clearance_margin = 0.01;
};

// `map` is the inflated planning map; its occupied cell centres are the obstacle points.
// With `body` set, every polytope also keeps body.radius + options.clearance_margin from every
// occupied box of body.obstacles and from every face of body.faces wherever the path segment it
// holds does (where the path comes closer, the polytope keeps what the path has;
// Corridor::body_clearance says what was kept). Polytopes always stay inside the map box.
// Fails (invalid_argument) on an empty path or one that leaves the map or crosses an obstacle.
Result<Corridor> build_corridor(const VoxelMap& map, const std::vector<Eigen::Vector3d>& path,
                                const CorridorOptions& options = {},
                                const BodyClearance& body = {});

// The path build_corridor decomposes: collinear runs merged, long segments split. With `body`
// set, a shortcut chord must also keep radius + clearance_margin from the obstacle boxes.
std::vector<Eigen::Vector3d> simplify_path(const VoxelMap& map,
                                           const std::vector<Eigen::Vector3d>& path,
                                           const CorridorOptions& options = {},
                                           const BodyClearance& body = {});

}  // namespace mpb
