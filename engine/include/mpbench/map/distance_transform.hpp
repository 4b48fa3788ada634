#pragma once
// Exact Euclidean distance transform (Felzenszwalb and Huttenlocher, "Distance Transforms of
// Sampled Functions", 2012): squared distance from every cell centre to the nearest seed cell
// centre, in cell units, in O(cells) by three passes of the 1-D lower-envelope algorithm.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace mpb {

// seeds[k] != 0 marks a seed cell; dims as in VoxelMap (x fastest). Cells with no seed in the
// grid get +infinity.
std::vector<double> squared_distance_transform(const std::vector<uint8_t>& seeds,
                                               const Eigen::Vector3i& dims);

// One 1-D pass over f[0..n) with stride into out (squared distances); exposed for tests.
void distance_transform_1d(const double* f, int n, double* d, int* v, double* z);

}  // namespace mpb
