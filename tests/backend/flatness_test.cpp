#include "mpbench/backend/flatness.hpp"

#include <gtest/gtest.h>

namespace mpb {
namespace {

TEST(FlatThrust, HoverNeedsWeightAndGradientMatchesDifferences) {
  const FlatThrust flat(1.5, 9.81);
  EXPECT_NEAR(flat.thrust(Eigen::Vector3d::Zero()), 1.5 * 9.81, 1e-12);
  EXPECT_NEAR(flat.thrust(Eigen::Vector3d(0, 0, -9.81)), 0, 1e-12);  // free fall
  const Eigen::Vector3d a(1.0, -2.0, 3.0);
  const Eigen::Vector3d g = flat.thrust_gradient(a);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = 1e-6 * Eigen::Vector3d::Unit(k);
    EXPECT_NEAR(g(k), (flat.thrust(a + e) - flat.thrust(a - e)) / 2e-6, 1e-6);
  }
}

}  // namespace
}  // namespace mpb
