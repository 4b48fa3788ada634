#pragma once
// Sampling a trajectory by distance travelled rather than by time, for collision checks that
// must not skip thin obstacles whatever the speed (paper, section V-A: "sampled every <= 0.05 m").
#include <vector>

#include "mpbench/trajectory/trajectory.hpp"

namespace mpb {

// Times 0 = t_0 < t_1 < ... < t_n = duration() such that the path between consecutive times is
// at most max_step_m long, with every piece boundary among them. On each polynomial piece the
// step h from s satisfies h * B(h) <= max_step_m, where
//   B(h) = sum_m ||p^(m)(s)|| h^(m-1) / (m-1)!   (m = 1 .. degree)
// bounds the speed on [s, s + h] rigorously (the velocity's Taylor series is finite), so the
// guarantee holds without sampling the speed. The bound is tight for small steps: a
// constant-speed segment takes length / max_step_m steps, accelerating ones a few more.
// Empty for an empty trajectory or max_step_m <= 0.
std::vector<double> spatial_sample_times(const Trajectory& t, double max_step_m);

}  // namespace mpb
