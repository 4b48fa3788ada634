#pragma once
#include <Eigen/Core>

namespace mpb {

// One planning query: fly from start to goal (at rest at both ends).
struct Problem {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal = Eigen::Vector3d::Zero();
};

}  // namespace mpb
