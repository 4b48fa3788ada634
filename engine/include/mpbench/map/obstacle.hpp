#pragma once
// Obstacle maps (paper, section III-A): cylinders, ellipsoids, convex polytopes, rings (tori)
// and gates placed uniformly in free space until each kind's share of a target occupied fraction
// is reached.
#include <cstdint>

#include "mpbench/core/params.hpp"
#include "mpbench/core/result.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {

ParamSpecs obstacle_params();

// `params` are resolved obstacle parameters; those left at their "draw" sentinel (-1: the
// fraction and the shares) are drawn from the seed and written back into the record.
// `given` says which keys the caller set (the others keep their random defaults).
Result<Environment> generate_obstacle(ParamValues params, const nlohmann::json& given,
                                      uint64_t seed);

}  // namespace mpb
