#pragma once
// A default 20 x 10 x 5 m generated map (0.1 m voxels, 0.3 m inflation) and its first problem,
// shared by the sampling front-ends' tests.
#include <string>

#include <gtest/gtest.h>

#include "mpbench/map/environment.hpp"
#include "mpbench/map/problem.hpp"
#include "mpbench/map/problems.hpp"

namespace mpb::test {

struct GeneratedCase {
  VoxelMap map;
  Problem problem;
};

// `params`: generator parameters (null = the generator's defaults).
inline GeneratedCase generated_case(const std::string& kind, uint64_t seed,
                                    const nlohmann::json& params = nullptr) {
  auto env = generate_environment(kind, params, seed);
  EXPECT_TRUE(env.ok()) << env.error().message;
  GeneratedCase c{env->rasterize(0.1).inflated(0.3), {}};
  const auto problems = sample_problems(c.map, env->record, 1, seed);
  EXPECT_EQ(problems.size(), 1u);
  if (!problems.empty()) c.problem = problems[0];
  return c;
}

}  // namespace mpb::test
