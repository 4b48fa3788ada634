#pragma once
// What the "ompl:" planners add to the shared OMPL set-up (ompl_support.hpp): every unit of
// work is counted, since an iteration budget for these planners is a number of state draws,
// collision checks and informed draws, the units of work all of them share. Private to
// mpbench_frontend (it includes OMPL).
#include <atomic>
#include <cstdint>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/ProjectionEvaluator.h>
#include <ompl/base/SpaceInformation.h>

namespace mpb::ompl_geometric {

// Path length (OMPL's default threshold of 0 is never "good enough", so optimising planners use
// their whole budget, as RRT* does in the paper) whose informed sampler is BallInformedSampler:
// exact for the goal ball, seeded per plan from `seed` (one stream per allocation), and counting
// each draw into `draws`.
ompl::base::OptimizationObjectivePtr counting_path_length(const ompl::base::SpaceInformationPtr& si,
                                                          std::atomic<int64_t>& draws,
                                                          std::uint_fast32_t seed);

// OMPL's default projection of R^3 (used by KPIECE, SBL, PDST, STRIDE, ProjEST): a random
// linear map to 2-D with orthonormal rows, each column scaled by the inverse of the box's extent
// on that axis, here drawn from an RNG seeded with `seed` (OMPL's own draws from an unseeded
// one, so those planners were not reproducible). Set up and ready to register.
ompl::base::ProjectionEvaluatorPtr seeded_default_projection(const ompl::base::StateSpacePtr& space,
                                                             std::uint_fast32_t seed);

}  // namespace mpb::ompl_geometric
