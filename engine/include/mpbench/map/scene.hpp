#pragma once
// A Scene of analytic primitives (the generators' output) and its rasterisation into a VoxelMap
// at any resolution, so one map can be gridded at the ECS resolution (0.2 m) and at the planning
// resolution (0.1 m). A cell is occupied iff its centre is inside some primitive.
#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "mpbench/map/voxel_map.hpp"

namespace mpb {

// Each primitive has a pose (centre + rotation whose columns are the local axes) where it
// needs one, a membership test `contains(p)` and a world-axis bounding box `bounds()` that the
// rasteriser uses to visit only nearby cells.

// An oriented box: |R^T (p - c)|_i <= half_extents_i. Maze walls, floors and ceilings.
struct WallBox {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();
  bool contains(const Eigen::Vector3d& p) const;
  Eigen::AlignedBox3d bounds() const;
};

// A solid cylinder around the local z axis, |z_local| <= half_height.
struct Cylinder {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double radius = 0;
  double half_height = 0;
  bool contains(const Eigen::Vector3d& p) const;
  Eigen::AlignedBox3d bounds() const;
};

// sum_i ((R^T (p - c))_i / semi_axes_i)^2 <= 1.
struct Ellipsoid {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d semi_axes = Eigen::Vector3d::Zero();
  bool contains(const Eigen::Vector3d& p) const;
  Eigen::AlignedBox3d bounds() const;
};

// H-representation {p : A p <= b}. The bounding box is supplied by whoever builds the polytope
// (computing it from A, b would need a linear program); it must contain the polytope.
struct ConvexPolytope {
  Eigen::MatrixX3d A;
  Eigen::VectorXd b;
  Eigen::AlignedBox3d box;
  bool contains(const Eigen::Vector3d& p) const;
  Eigen::AlignedBox3d bounds() const { return box; }
};

// A torus: the points within minor_radius of the circle of major_radius around the local z axis
// (the ring's normal) through the centre. A racing ring when the normal is horizontal.
struct Ring {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double major_radius = 0;
  double minor_radius = 0;
  bool contains(const Eigen::Vector3d& p) const;
  Eigen::AlignedBox3d bounds() const;
};

// A rectangular frame in the local x-z plane, depth along local y: the outer box minus the
// opening |x| < half_width - bar, |z| < half_height - bar.
struct Gate {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  double half_width = 0;
  double half_height = 0;
  double half_depth = 0;
  double bar = 0;  // thickness of the frame's bars
  bool contains(const Eigen::Vector3d& p) const;
  Eigen::AlignedBox3d bounds() const;
};

using Primitive = std::variant<WallBox, Cylinder, Ellipsoid, ConvexPolytope, Ring, Gate>;

bool primitive_contains(const Primitive& primitive, const Eigen::Vector3d& p);
Eigen::AlignedBox3d primitive_bounds(const Primitive& primitive);

struct Scene {
  std::vector<Primitive> primitives;
};

// Marks every cell of `map` whose centre lies inside `primitive` (only cells in its bounding box
// are visited). Returns how many cells changed from free to occupied.
size_t rasterize_into(const Primitive& primitive, VoxelMap& map);

// dims = ceil(size / resolution) from `origin` (VoxelMap::covering).
VoxelMap rasterize(const Scene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                   double resolution);

// A rotation about the world z axis by `yaw` radians (the generators' common pose).
Eigen::Matrix3d yaw_rotation(double yaw);

}  // namespace mpb
