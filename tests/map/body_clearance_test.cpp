#include "mpbench/map/body_clearance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mpbench/core/rng.hpp"

namespace mpb {
namespace {

// Reference for inflated_with_faces: the map inflated by the plain rule, plus every cell that a
// layer of occupied cells just outside one face blocks when it is inflated by that face's margin,
// for each face with a margin.
VoxelMap wrapped_reference(const VoxelMap& map, double radius, const FaceMargins& faces) {
  const double res = map.resolution();
  VoxelMap out = map.inflated(radius);
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      const double margin = side == 0 ? faces.lo[axis] : faces.hi[axis];
      if (!(margin > 0)) continue;
      VoxelMap wrapped(map.origin().array() - res, res, map.dims() + Eigen::Vector3i::Constant(2));
      for (size_t k = 0; k < wrapped.cell_count(); ++k) {
        const Eigen::Vector3i w = wrapped.unlinear(k);
        wrapped.set_occupied(k, w[axis] == (side == 0 ? 0 : wrapped.dims()[axis] - 1));
      }
      const VoxelMap grown = wrapped.inflated(margin);
      for (size_t k = 0; k < out.cell_count(); ++k)
        if (grown.occupied(out.unlinear(k) + Eigen::Vector3i::Ones())) out.set_occupied(k);
    }
  return out;
}

TEST(BodyClearance, FacesInflateAsALayerOfObstaclesOutsideThemWould) {
  Rng rng(7);
  for (double margin : {0.0, 0.05, 0.1, 0.21, 0.25, 0.3, 0.45}) {
    for (double fill : {0.0, 0.01}) {
      VoxelMap map(Eigen::Vector3d(-1, 2, 0.5), 0.1, Eigen::Vector3i(23, 17, 11));
      for (size_t k = 0; k < map.cell_count(); ++k) map.set_occupied(k, rng.bernoulli(fill));
      FaceMargins uneven;  // every face its own margin, some none
      uneven.lo = Eigen::Vector3d(margin, 0, margin);
      uneven.hi = Eigen::Vector3d(0, margin / 2, 2 * margin);
      for (const FaceMargins& faces :
           {FaceMargins::floor(margin), FaceMargins::every(margin), uneven}) {
        SCOPED_TRACE(testing::Message() << "margin " << margin << " fill " << fill << " faces lo "
                                        << faces.lo.transpose() << " hi " << faces.hi.transpose());
        const VoxelMap got = inflated_with_faces(map, 0.3, faces);
        ASSERT_EQ(got.dims(), map.dims());
        ASSERT_EQ(got.origin(), map.origin());
        EXPECT_EQ(got.occupancy(), wrapped_reference(map, 0.3, faces).occupancy());
      }
    }
  }
}

// On an empty map at 0.1 m with the faces grown by the trials' 0.3 m planning inflation, the
// three cells next to each face are blocked and every point of a free cell is at least 0.3 m
// inside the box: a path through free cells keeps the whole inflation from the floor, the
// ceiling and the sides, as it does from an occupied cell's centre. A face radius that is not a
// whole number of cells (0.21 m) keeps more than face_radius - res (0.2 m).
TEST(BodyClearance, FreeCellsKeepTheInflationFromEveryFace) {
  const VoxelMap map(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(40, 30, 20));
  auto nearest_free_point = [&](const VoxelMap& inflated, size_t& free_cells) {
    double nearest = INFINITY;
    free_cells = 0;
    for (size_t k = 0; k < inflated.cell_count(); ++k) {
      if (inflated.occupied(k)) continue;
      ++free_cells;
      const Eigen::Vector3d cell_lo = inflated.to_center(inflated.unlinear(k)).array() - 0.05;
      const Eigen::Vector3d cell_hi = cell_lo.array() + 0.1;
      nearest = std::min({nearest, face_distance(map, cell_lo), face_distance(map, cell_hi)});
    }
    return nearest;
  };
  size_t free_cells = 0;
  EXPECT_NEAR(
      nearest_free_point(inflated_with_faces(map, 0.3, FaceMargins::every(0.3)), free_cells), 0.3,
      1e-9);
  EXPECT_EQ(free_cells, size_t{34 * 24 * 14});
  EXPECT_NEAR(
      nearest_free_point(inflated_with_faces(map, 0.3, FaceMargins::every(0.21)), free_cells), 0.2,
      1e-9);
  EXPECT_EQ(free_cells, size_t{36 * 26 * 16});
  // The plain inflation leaves an empty map empty: the floor is not an obstacle to it. The
  // trials' floor alone blocks the three lowest layers.
  EXPECT_EQ(map.inflated(0.3).occupied_count(), 0u);
  EXPECT_EQ(inflated_with_faces(map, 0.3, FaceMargins::floor(0.3)).occupied_count(),
            size_t{40 * 30 * 3});
  // A map thinner than twice the radius has no room left at all.
  const VoxelMap thin(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(40, 30, 6));
  EXPECT_EQ(inflated_with_faces(thin, 0.3, FaceMargins::every(0.3)).occupied_count(),
            thin.cell_count());
  EXPECT_EQ(inflated_with_faces(thin, 0, FaceMargins::floor(INFINITY)).occupied_count(),
            thin.cell_count());
}

TEST(BodyClearance, FaceDistanceIsTheNearestFace) {
  const VoxelMap map(Eigen::Vector3d(-1, 2, 0.5), 0.1, Eigen::Vector3i(40, 30, 20));
  EXPECT_NEAR(face_distance(map, {0, 3, 0.51}), 0.01, 1e-12);  // the floor, 1 cm below
  EXPECT_NEAR(face_distance(map, {2.9, 3, 1.5}), 0.1, 1e-12);  // the x = 3 side
  EXPECT_NEAR(face_distance(map, {1, 3.5, 1.5}), 1.0, 1e-12);  // centre: half the height
  EXPECT_EQ(face_distance(map, {1, 3.5, 0.4}), 0);             // below the floor
  EXPECT_EQ(face_distance(map, {NAN, 3.5, 1}), 0);
}

}  // namespace
}  // namespace mpb
