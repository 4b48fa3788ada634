#include "mpbench/corridor/corridor.hpp"

#include <gtest/gtest.h>

#include <cstdio>

#include "backend/backend_fixtures.hpp"
#include "mpbench/backend/gcopter.hpp"
#include "mpbench/corridor/box_clearance.hpp"
#include "mpbench/corridor/ellipsoid_decomposition.hpp"
#include "mpbench/map/body_clearance.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/problems.hpp"
#include "mpbench/sim/clearance_map.hpp"

namespace mpb {
namespace {

Polytope unit_cube() {
  Polytope p;
  p.A.resize(6, 3);
  p.b.resize(6);
  for (int k = 0; k < 3; ++k) {
    p.A.row(2 * k) = Eigen::RowVector3d::Unit(k);
    p.b(2 * k) = 1;
    p.A.row(2 * k + 1) = -Eigen::RowVector3d::Unit(k);
    p.b(2 * k + 1) = 0;
  }
  return p;
}

TEST(Polytope, CubeHasEightVerticesAndRedundantPlanesAreRemoved) {
  Polytope p = unit_cube();
  EXPECT_EQ(polytope_vertices(p).size(), 8u);
  // x + y <= 3 never touches the cube; x + y + z <= 3 touches it at a single vertex only.
  Polytope extra = p;
  extra.A.conservativeResize(8, 3);
  extra.b.conservativeResize(8);
  extra.A.row(6) << 1, 1, 0;
  extra.b(6) = 3;
  extra.A.row(7) << 1, 1, 1;
  extra.b(7) = 3;
  const Polytope reduced = remove_redundant(extra);
  EXPECT_EQ(reduced.faces(), 6);
  // A plane cutting a corner off is kept.
  extra.b(7) = 2.5;
  EXPECT_EQ(remove_redundant(extra).faces(), 7);
}

TEST(EllipsoidDecomposition, ExcludesEveryPointAndKeepsTheSegment) {
  Rng rng(7);
  std::vector<Eigen::Vector3d> points;
  const Eigen::Vector3d p1(-1, 0, 0), p2(1, 0.2, 0.1);
  while (points.size() < 300) {
    const Eigen::Vector3d q =
        rng.uniform_in_box(Eigen::Vector3d(-2, -2, -2), Eigen::Vector3d(2, 2, 2));
    // Keep points off a 0.1 m tube around the segment.
    const Eigen::Vector3d d = p2 - p1;
    const double s = std::clamp((q - p1).dot(d) / d.squaredNorm(), 0.0, 1.0);
    if ((p1 + s * d - q).norm() > 0.1) points.push_back(q);
  }
  SegmentDecomposition out;
  ASSERT_TRUE(decompose_segment(p1, p2, Eigen::Vector3d::Constant(-2), Eigen::Vector3d::Constant(2),
                                points, {}, out));
  for (const auto& q : points) EXPECT_GT(out.polytope.violation(q), 0);
  for (double s = 0; s <= 1.0; s += 0.05) EXPECT_LT(out.polytope.violation(p1 + s * (p2 - p1)), 0);
  // The ellipsoid itself holds no point.
  for (const auto& q : points) EXPECT_GE(out.ellipsoid.distance(q), 1.0 - 1e-9);
}

TEST(EllipsoidDecomposition, PointOnTheSegmentIsRejected) {
  SegmentDecomposition out;
  EXPECT_FALSE(decompose_segment({0, 0, 0}, {1, 0, 0}, Eigen::Vector3d::Constant(-1),
                                 Eigen::Vector3d::Constant(2), {{0.5, 0, 0}}, {}, out));
}

// Checks the corridor properties of the acceptance criteria on one problem.
void expect_valid_corridor(const VoxelMap& map, const Corridor& c) {
  ASSERT_EQ(c.polytopes.size() + 1, c.path.size());
  std::vector<Eigen::Vector3d> occupied;
  for (size_t k = 0; k < map.cell_count(); ++k)
    if (map.occupied(k)) occupied.push_back(map.to_center(map.unlinear(k)));
  for (size_t i = 0; i < c.polytopes.size(); ++i) {
    const Polytope& P = c.polytopes[i];
    for (int s = 0; s <= 20; ++s) {
      const Eigen::Vector3d p = c.path[i] + (c.path[i + 1] - c.path[i]) * (s / 20.0);
      ASSERT_LT(P.violation(p), 0) << "polytope " << i << " misses its segment at s=" << s;
    }
    for (const auto& q : occupied)
      ASSERT_GT(P.violation(q), 0) << "polytope " << i << " holds an obstacle";
    const auto vertices = polytope_vertices(P);
    ASSERT_GE(vertices.size(), 4u);
    for (const auto& v : vertices) {
      ASSERT_TRUE((v.array() >= map.origin().array() - 1e-9).all());
      ASSERT_TRUE((v.array() <= map.max_corner().array() + 1e-9).all());
    }
    if (i + 1 < c.polytopes.size()) {
      // The shared waypoint is strictly inside both, so the overlap has interior.
      ASSERT_LT(P.violation(c.path[i + 1]), 0);
      ASSERT_LT(c.polytopes[i + 1].violation(c.path[i + 1]), 0);
    }
  }
}

TEST(Corridor, FiftyRandomProblemsCoverPathInFreeSpaceAndOverlap) {
  const Eigen::Vector3d size(8, 5, 3);
  int checked = 0;
  for (uint64_t seed = 1; checked < 50; ++seed) {
    ASSERT_LT(seed, 200u) << "too few solvable problems";
    const auto m = seed % 2 ? test::obstacle_map(seed, size, 12) : test::maze_map(seed, size, 3);
    Rng rng(seed * 31);
    const Eigen::Vector3d start = test::random_free_point(m.inflated, rng);
    const Eigen::Vector3d goal = test::random_free_point(m.inflated, rng);
    if ((goal - start).norm() < 3) continue;
    const auto path = test::grid_path(m.inflated, start, goal);
    if (!path) continue;
    const auto corridor = build_corridor(m.inflated, *path);
    ASSERT_TRUE(corridor.ok()) << corridor.error().message;
    SCOPED_TRACE(seed);
    expect_valid_corridor(m.inflated, *corridor);
    // Collinear runs are merged: far fewer polytopes than grid steps.
    EXPECT_LT(corridor->polytopes.size(), path->size());
    ++checked;
  }
}

TEST(BoxClearance, SegmentBoxClosestPointsAgainstDenseSampling) {
  Rng rng(5);
  const Eigen::Vector3d lo(0, 0, 0), hi(0.1, 0.1, 0.1);
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d a =
        rng.uniform_in_box(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.6));
    const Eigen::Vector3d b =
        rng.uniform_in_box(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.6));
    const SegmentBoxClosest c = segment_box_closest(a, b, lo, hi);
    double sampled = INFINITY;
    for (int k = 0; k <= 20000; ++k) {
      const Eigen::Vector3d p = a + (b - a) * (k / 20000.0);
      sampled = std::min(sampled, (lo - p).cwiseMax(p - hi).cwiseMax(0.0).norm());
    }
    EXPECT_LE(c.distance, sampled + 1e-12);
    EXPECT_GE(c.distance, sampled - 1e-4 * (b - a).norm());
    EXPECT_NEAR((c.on_box - c.on_segment).norm(), c.distance, 1e-12);
    EXPECT_TRUE((c.on_box.array() >= lo.array() - 1e-15).all() &&
                (c.on_box.array() <= hi.array() + 1e-15).all());
  }
}

// The robot-clearance property on generated maps: with the body given, a gcopter trajectory
// through the corridor, sampled every 1 cm, keeps at least the robot radius from every occupied
// cell box of the un-inflated map (ClearanceMap, the trial's own collision check); and sampled
// points of every polytope keep the radius plus the margin. Without the body the same corridors
// let trajectories collide (the reason for it).
TEST(Corridor, TrajectoriesInsideKeepTheRobotRadiusFromObstacleBoxes) {
  const nlohmann::json size = {{"size_x", 10.0}, {"size_y", 6.0}, {"size_z", 4.0}};
  const RobotLimits robot;
  const CorridorOptions options;
  int checked = 0, closer_without = 0, unsolved = 0;
  double worst = INFINITY;
  for (uint64_t seed = 1; checked < 60; ++seed) {
    ASSERT_LT(seed, 200u) << "too few problems";
    auto env = generate_environment(seed % 3 ? "obstacle" : "maze", size, seed);
    ASSERT_TRUE(env.ok()) << env.error().message;
    const VoxelMap raw = env->rasterize(0.1);
    // As the trials plan: the floor is an obstacle (and ClearanceMap counts it).
    const FaceMargins floor = FaceMargins::floor(0.3);
    const VoxelMap inflated = inflated_with_faces(raw, 0.3, floor);
    const ClearanceMap clearance(raw);
    const BodyClearance body{&raw, robot.radius, floor};
    const BodyClearance filter{&raw, robot.radius + options.clearance_margin, floor};
    for (const Problem& p : sample_problems(inflated, env->record, 2, seed, 5.0, filter)) {
      SCOPED_TRACE(seed);
      const auto path = test::grid_path(inflated, p.start, p.goal);
      if (!path) continue;
      std::vector<Eigen::Vector3d> waypoints = *path;
      waypoints.front() = p.start;  // the problem's points, not their cells' centres
      waypoints.back() = p.goal;
      const auto corridor = build_corridor(inflated, waypoints, options, body);
      ASSERT_TRUE(corridor.ok()) << corridor.error().message;
      ASSERT_NEAR(corridor->body_clearance, robot.radius + options.clearance_margin, 1e-12);
      expect_valid_corridor(inflated, *corridor);
      for (const Polytope& P : corridor->polytopes) {
        const auto vertices = polytope_vertices(P);
        Rng mix(seed);
        for (int k = 0; k < 200; ++k) {  // random convex combinations of the vertices
          Eigen::Vector3d q = Eigen::Vector3d::Zero();
          double total = 0;
          for (const auto& v : vertices) {
            const double w = std::pow(mix.uniform(0, 1), 4);
            q += w * v;
            total += w;
          }
          q /= total;
          ASSERT_GE(clearance.clearance(q, 1.0), robot.radius + options.clearance_margin - 1e-9);
        }
      }
      FrontEndResult front;
      front.status = FrontEndStatus::solved;
      front.path = waypoints;
      BackEndRequest request;
      request.corridor = &*corridor;
      request.frontend = &front;
      request.problem = p;
      const BackEndResult r = GcopterBackEnd(GcopterOptions{}).optimize(request);
      if (!r.success()) {  // e.g. a 1.03 cm corridor excursion against gcopter's 1 cm tolerance
        ++unsolved;
        continue;
      }
      const CollisionReport report = clearance.check(r.trajectory, robot.radius, 0.01);
      EXPECT_FALSE(report.collision) << "min clearance " << report.min_clearance_m;
      worst = std::min(worst, report.min_clearance_m);

      const auto bare = build_corridor(inflated, waypoints, options);
      ASSERT_TRUE(bare.ok());
      request.corridor = &*bare;
      const BackEndResult loose = GcopterBackEnd(GcopterOptions{}).optimize(request);
      if (loose.success() && clearance.check(loose.trajectory, robot.radius, 0.01).collision)
        ++closer_without;
      ++checked;
    }
  }
  EXPECT_GE(worst, robot.radius);
  EXPECT_GT(closer_without, 0);
  EXPECT_LE(unsolved, 3);
  std::printf(
      "worst clearance %.4f m over %d problems (%d unsolved); %d collided without the "
      "body\n",
      worst, checked, unsolved, closer_without);
}

TEST(Corridor, LongStraightSegmentsAreSplit) {
  VoxelMap map = VoxelMap::covering(Eigen::Vector3d::Zero(), {12, 3, 3}, 0.1);
  const auto corridor = build_corridor(map, {{0.55, 1.55, 1.55}, {11.55, 1.55, 1.55}});
  ASSERT_TRUE(corridor.ok());
  CorridorOptions defaults;
  EXPECT_EQ(corridor->polytopes.size(),
            static_cast<size_t>(std::ceil(11.0 / defaults.max_segment_length)));
  expect_valid_corridor(map, *corridor);
}

TEST(Corridor, BadPathsAreErrorsNotCrashes) {
  const auto m = test::obstacle_map(3, {6, 4, 3}, 0);
  EXPECT_FALSE(build_corridor(m.inflated, {}).ok());
  EXPECT_FALSE(build_corridor(m.inflated, {{1, 1, 1}}).ok());
  EXPECT_FALSE(build_corridor(m.inflated, {{1, 1, 1}, {1, 1, 1}}).ok());
  EXPECT_FALSE(build_corridor(m.inflated, {{1, 1, 1}, {NAN, 1, 1}}).ok());
  EXPECT_FALSE(build_corridor(m.inflated, {{1, 1, 1}, {9, 1, 1}}).ok());  // leaves the map
  VoxelMap walled = m.inflated;
  test::fill_box(walled, {2.9, 0, 0}, {3.1, 4, 3});
  const auto crossing = build_corridor(walled, {{1.05, 1.05, 1.05}, {5.05, 1.05, 1.05}});
  ASSERT_FALSE(crossing.ok());
  EXPECT_NE(crossing.error().message.find("obstacle"), std::string::npos);
}

// A path planned next to the floor (through the lowest free cells of the face-inflated map, 0.25 m
// up) and along a side face: every polytope lies inside the map box shrunk by radius + margin, so
// a back-end trajectory keeps the robot radius from the floor and the walls. Before, the
// polytopes reached the faces and gcopter flew such a path 2 cm above the floor.
TEST(Corridor, PathsNextToTheFloorKeepTheRadiusFromEveryFace) {
  const RobotLimits robot;
  const CorridorOptions options;
  const double need = robot.radius + options.clearance_margin;
  auto m = test::obstacle_map(4, {12, 6, 4}, 0);
  test::fill_box(m.raw, {5.5, 0, 0}, {6.5, 4, 4});     // a wall to go round, by the y = 6 face
  const FaceMargins faces = FaceMargins::every(need);  // every face an obstacle
  const VoxelMap inflated = inflated_with_faces(m.raw, 0.3, faces);
  const Eigen::Vector3d start(1.05, 1.05, 0.25), goal(10.95, 1.05, 0.25);
  ASSERT_TRUE(inflated.free(start) && inflated.free(goal));
  const auto path = test::grid_path(inflated, start, goal);
  ASSERT_TRUE(path);
  const BodyClearance body{&m.raw, robot.radius, faces};
  const auto corridor = build_corridor(inflated, *path, options, body);
  ASSERT_TRUE(corridor.ok()) << corridor.error().message;
  EXPECT_NEAR(corridor->body_clearance, need, 1e-12);
  const Eigen::Vector3d lo = m.raw.origin().array() + need;
  const Eigen::Vector3d hi = m.raw.max_corner().array() - need;
  auto lowest_vertex = [&](const Corridor& c) {
    double lowest = INFINITY;
    for (const Polytope& P : c.polytopes)
      for (const auto& v : polytope_vertices(P)) {
        EXPECT_TRUE((v.array() >= lo.array() - 1e-9).all() &&
                    (v.array() <= hi.array() + 1e-9).all())
            << "vertex " << v.transpose() << " outside the shrunk box";
        lowest = std::min(lowest, v.z());
      }
    return lowest;
  };
  EXPECT_LT(lowest_vertex(*corridor), 0.25);  // below the path: the polytopes are not flat
  // On the plain inflation no obstacle point lies near the floor: the shrunk box alone keeps the
  // polytopes off it, and its floor face is the one that binds.
  const auto on_plain = build_corridor(m.raw.inflated(0.3), *path, options, body);
  ASSERT_TRUE(on_plain.ok()) << on_plain.error().message;
  EXPECT_NEAR(lowest_vertex(*on_plain), need, 1e-9);
  // The trials' body keeps off the floor alone: the floor still binds, a side face does not (the
  // local box of a segment at y = 1.05 reaches y = 0.05, closer than the body keeps).
  const BodyClearance floor_only{&m.raw, robot.radius, FaceMargins::floor(need)};
  const auto trials = build_corridor(m.raw.inflated(0.3), *path, options, floor_only);
  ASSERT_TRUE(trials.ok()) << trials.error().message;
  double lowest = INFINITY, nearest_side = INFINITY;
  for (const Polytope& P : trials->polytopes)
    for (const auto& v : polytope_vertices(P)) {
      lowest = std::min(lowest, v.z());
      nearest_side = std::min({nearest_side, v.x(), 12 - v.x(), v.y(), 6 - v.y()});
    }
  EXPECT_NEAR(lowest, need, 1e-9);
  EXPECT_NEAR(nearest_side, 0.05, 1e-9);

  FrontEndResult front;
  front.status = FrontEndStatus::solved;
  front.path = *path;
  BackEndRequest request;
  request.corridor = &*corridor;
  request.frontend = &front;
  request.problem = {start, goal};
  const BackEndResult r = GcopterBackEnd(GcopterOptions{}).optimize(request);
  ASSERT_TRUE(r.success()) << r.reason;
  double nearest_face = INFINITY;
  for (const auto& s : r.trajectory.sample(0.01))
    nearest_face = std::min(
        {nearest_face, (s.p - m.raw.origin()).minCoeff(), (m.raw.max_corner() - s.p).minCoeff()});
  // gcopter accepts samples up to corridor_tolerance (1 cm) outside its polytopes.
  EXPECT_GE(nearest_face, robot.radius);
}

// Where the path itself comes closer to a face than radius + margin (a small inflation), the
// polytope holds the path anyway and body_clearance reports what was kept.
TEST(Corridor, APathCloserToAFaceThanTheBodyIsKeptAndReported) {
  const VoxelMap raw(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(60, 30, 30));
  const VoxelMap inflated = inflated_with_faces(raw, 0.1, FaceMargins::floor(0.1));
  const std::vector<Eigen::Vector3d> path{{0.5, 1.5, 0.15}, {5.5, 1.5, 0.15}};
  const auto corridor = build_corridor(inflated, path, {}, {&raw, 0.2, FaceMargins::floor(0.1)});
  ASSERT_TRUE(corridor.ok()) << corridor.error().message;
  EXPECT_NEAR(corridor->body_clearance, 0.15 - 1e-4, 1e-12);
  for (size_t i = 0; i < corridor->polytopes.size(); ++i) {
    EXPECT_LE(corridor->polytopes[i].violation(corridor->path[i]), 1e-9);
    EXPECT_LE(corridor->polytopes[i].violation(corridor->path[i + 1]), 1e-9);
  }
}

}  // namespace
}  // namespace mpb
