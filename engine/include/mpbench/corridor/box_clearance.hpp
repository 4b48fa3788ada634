#pragma once
// Clearance of segments and polytopes from the occupied cells of a map taken as boxes: what keeps
// the whole robot, a ball of radius r, clear of obstacles anywhere in a corridor. Obstacle points
// (cell centres, as Liu et al. and the paper use) are not enough: a polytope that excludes every
// blocked centre can still reach into the blocked cells, and the inflation margin is eaten.
#include <vector>

#include <Eigen/Core>

#include "mpbench/corridor/polytope.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

// The closest points of segment a-b and the box [lo, hi], and their distance (exact: the squared
// distance is a convex piecewise quadratic in the segment parameter, minimised piece by piece).
struct SegmentBoxClosest {
  double distance = 0;
  Eigen::Vector3d on_segment = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_box = Eigen::Vector3d::Zero();
};
SegmentBoxClosest segment_box_closest(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);

// The distance from segment a-b to the nearest occupied cell box of `obstacles` when it is below
// `horizon`; otherwise `horizon`. Visits only the cells within `horizon` of the segment.
double segment_clearance(const VoxelMap& obstacles, const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b, double horizon);

// Adds half-spaces to `polytope`, which contains segment a-b, until every box [lo, lo + size]
// (`box_lo` lists their lower corners) lies at least `clearance` outside it, so that a ball of
// radius `clearance` anywhere in the polytope touches none of them. A box already that far
// beyond one face is left alone; for the others, nearest to the segment first, the plane is
// normal to the segment-box gap, `clearance` before the box. Where a box comes within
// `clearance` of the segment itself no polytope holding the segment can keep it, and the plane
// keeps what the segment has (its gap less 0.1 mm). Returns the clearance achieved over all
// boxes (`clearance` when every box could be kept that far); `added` counts the new planes.
double keep_boxes_clear(Polytope& polytope, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const std::vector<Eigen::Vector3d>& box_lo, double size, double clearance,
                        int& added);

}  // namespace mpb
