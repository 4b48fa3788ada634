#pragma once
// Convex decomposition of free space around one line segment (Liu et al. 2017, RA-L, "Planning
// dynamically feasible trajectories for quadrotors using safe flight corridors in 3-D complex
// environments", section III): grow an ellipsoid along the segment until it touches obstacle
// points, then cut the tangent half-spaces of its inflations at the nearest points.
#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/corridor/polytope.hpp"

namespace mpb {

// (Named apart from the scene's Ellipsoid in map/scene.hpp: one name, one type.)
struct SegmentEllipsoid {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // columns: principal axes (first = segment)
  Eigen::Vector3d axes = Eigen::Vector3d::Ones();   // semi-axis lengths
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  // ||diag(1/axes) R^T (p - center)||: < 1 inside.
  double distance(const Eigen::Vector3d& p) const {
    return (R.transpose() * (p - center)).cwiseQuotient(axes).norm();
  }
};

struct SegmentDecompositionOptions {
  double axial_margin = 0.025;  // m; semi-major axis = L/2 + this, so both ends are interior
  double obstacle_radius = 0;   // m; half-spaces are pulled in by this (at most half the gap)
  double min_clearance = 1e-4;  // m; smallest pull-in, so obstacle points end strictly outside
};

// Reusable scratch so that decomposing many segments allocates only while the point set grows.
struct SegmentDecomposition {
  SegmentEllipsoid ellipsoid;
  Polytope polytope;
  std::vector<double> distance;  // scratch: ellipsoid distance of each point
  std::vector<int> order;        // scratch: points by increasing distance
};

// Decomposes the free space around segment p1-p2 inside the axis-aligned box [lo, hi] (which
// must contain the segment), avoiding `points`. Returns false when an obstacle point lies on
// the segment itself (no corridor exists). The result is redundancy-free and contains the
// segment; every point of `points` is strictly outside it.
bool decompose_segment(const Eigen::Vector3d& p1, const Eigen::Vector3d& p2,
                       const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                       const std::vector<Eigen::Vector3d>& points,
                       const SegmentDecompositionOptions& options, SegmentDecomposition& out);

}  // namespace mpb
