#pragma once
// The R^3 planning problem every "ompl:" planner solves (private to mpbench_frontend: it
// includes OMPL). States are positions in the map's box; a state is valid when its voxel is free
// on the inflated map; a motion is valid when the exact voxel traversal of the segment is free
// (no discretised checks that could skip a thin wall); the goal is a ball around the goal point.
// Every check is counted: an iteration budget for these planners is a number of collision checks,
// the one unit of work all of them share.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include "mpbench/core/rng.hpp"
#include "mpbench/frontend/frontend.hpp"

namespace mpb::ompl_geometric {

Eigen::Vector3d position(const ompl::base::State* s);

class VoxelStateChecker : public ompl::base::StateValidityChecker {
 public:
  VoxelStateChecker(const ompl::base::SpaceInformationPtr& si, const VoxelMap& map,
                    std::atomic<int64_t>& checks)
      : StateValidityChecker(si), map_(map), checks_(checks) {}
  bool isValid(const ompl::base::State* s) const override;

 private:
  const VoxelMap& map_;
  std::atomic<int64_t>& checks_;
};

class VoxelSegmentValidator : public ompl::base::MotionValidator {
 public:
  VoxelSegmentValidator(const ompl::base::SpaceInformationPtr& si, const VoxelMap& map,
                        std::atomic<int64_t>& checks)
      : MotionValidator(si), map_(map), checks_(checks) {}
  bool checkMotion(const ompl::base::State* a, const ompl::base::State* b) const override;
  // For planners that keep the free part of a blocked motion (RRT-Connect, KPIECE, SBL, ...): the
  // last free point, found by bisection on the exact segment check to 1/1024 of the motion.
  bool checkMotion(const ompl::base::State* a, const ompl::base::State* b,
                   std::pair<ompl::base::State*, double>& last_valid) const override;

 private:
  const VoxelMap& map_;
  std::atomic<int64_t>& checks_;
};

// The ball of radius `threshold` around the goal; goal samples are uniform in it, drawn from a
// seeded mpb::Rng (guarded: PRM-style planners sample goals from their solution thread).
class GoalBall : public ompl::base::GoalSampleableRegion {
 public:
  GoalBall(const ompl::base::SpaceInformationPtr& si, const Eigen::Vector3d& goal, double threshold,
           uint64_t seed);
  double distanceGoal(const ompl::base::State* s) const override;
  void sampleGoal(ompl::base::State* s) const override;
  unsigned int maxSampleCount() const override;

 private:
  Eigen::Vector3d goal_;
  mutable std::mutex mutex_;
  mutable Rng rng_;
};

// Space information for `map`: bounds = the map's box, the sampler seeded from `seed`, the
// checks above counting into `checks`. Set up and ready for a problem definition.
ompl::base::SpaceInformationPtr make_space(const VoxelMap& map, uint64_t seed,
                                           std::atomic<int64_t>& checks);
// Start state, goal ball and the path-length objective (OMPL's default threshold of 0 is never
// "good enough", so optimising planners use their whole budget, as RRT* does in the paper). Its
// informed sampler counts each draw into `checks` (a unit of work like a collision check).
ompl::base::ProblemDefinitionPtr make_problem(const ompl::base::SpaceInformationPtr& si,
                                              const FrontEndRequest& request,
                                              std::atomic<int64_t>& checks);

}  // namespace mpb::ompl_geometric
