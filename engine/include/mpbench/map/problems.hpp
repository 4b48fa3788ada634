#pragma once
// Planning problems on a map (paper, section V-A): start/goal pairs in free space, at least a
// minimum distance apart, kept only when the grid planners' moves join them on the inflated
// planning map (26-connected without corner cutting, which connects exactly what face steps do).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "mpbench/map/body_clearance.hpp"
#include "mpbench/map/map_record.hpp"
#include "mpbench/map/problem.hpp"
#include "mpbench/map/voxel_map.hpp"

namespace mpb {

// True when a and b lie in free cells of `inflated` joined by legal moves of the grid planners:
// 26-connected, every cell of a move's box free. Equivalently by face steps (breadth-first
// search from a, stopping at b).
bool connected(const VoxelMap& inflated, const Eigen::Vector3d& a, const Eigen::Vector3d& b);

// Labels of the components of the free cells under the same moves (= 6-connected components):
// -1 for occupied cells, otherwise 0, 1, ... in order of each component's lowest linear index.
std::vector<int32_t> free_components(const VoxelMap& inflated);

// The attempt budget of sample_problems: this many draws per requested problem.
inline constexpr int kProblemAttemptsPerProblem = 2000;

// Up to `count` problems. A maze record's fixed problem comes first (problem 0) when it is free
// and connected on this map; the rest are drawn: start and goal uniform in the box, both in free
// cells, at least `min_distance` apart and in the same free component. With `body` set, the
// robot must also fit at both: each at least body.radius from every occupied box of
// body.obstacles (a free inflated cell alone does not ensure it: a point in its corner can be
// 1.7 cells from an obstacle box with a 3-cell inflation), and at least the larger of
// body.radius and the face's body.faces margin inside every face of the map (drawn from the box
// shrunk by the radius, kept when the margins hold too). After count *
// kProblemAttemptsPerProblem draws without enough pairs it returns fewer (the caller records the
// shortfall). Deterministic for (map, record, count, seed, min_distance, body).
std::vector<Problem> sample_problems(const VoxelMap& inflated, const MapRecord& record, int count,
                                     uint64_t seed, double min_distance = 14.0,
                                     const BodyClearance& body = {});

}  // namespace mpb
