#pragma once
// What the "ompl:" planners add to the shared OMPL set-up (ompl_support.hpp): every unit of
// work is counted, since an iteration budget for these planners is a number of collision checks
// and informed draws, the one unit of work all of them share. Private to mpbench_frontend (it
// includes OMPL).
#include <atomic>
#include <cstdint>

#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/SpaceInformation.h>

namespace mpb::ompl_geometric {

// Path length (OMPL's default threshold of 0 is never "good enough", so optimising planners use
// their whole budget, as RRT* does in the paper) whose informed sampler counts each draw into
// `checks`: the informed planners (InformedRRT*, SORRT*, BIT*, ...) reject many informed samples
// before any collision check, and a budget counted in checks alone would let them run on.
ompl::base::OptimizationObjectivePtr counting_path_length(const ompl::base::SpaceInformationPtr& si,
                                                          std::atomic<int64_t>& checks);

}  // namespace mpb::ompl_geometric
