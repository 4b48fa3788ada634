#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "backend/backend_fixtures.hpp"
#include "mpbench/backend/altro.hpp"
#include "mpbench/corridor/corridor.hpp"

namespace mpb {
namespace {

// Not a unit test: the solve-time benchmark of docs/altro.md on default-size 20 x 10 x 5 m maps
// (obstacle-like and maze-like fixtures, A* grid paths, the real corridor builder). Run with
//   mpbench_backend_tests --gtest_also_run_disabled_tests --gtest_filter='*AltroBenchmark*'
TEST(AltroBenchmark, DISABLED_DefaultMaps) {
  const Eigen::Vector3d size(20, 10, 5);
  for (const char* kind : {"obstacle", "maze"}) {
    std::vector<double> ms;
    int solved = 0, problems = 0, iterations = 0;
    for (uint64_t seed = 1; problems < 20 && seed < 200; ++seed) {
      const bool maze = kind[0] == 'm';
      const auto m = maze ? test::maze_map(seed, size, 4) : test::obstacle_map(seed, size, 40);
      Rng rng(seed * 17);
      const Eigen::Vector3d start = test::random_free_point(m.inflated, rng);
      const Eigen::Vector3d goal = test::random_free_point(m.inflated, rng);
      if ((goal - start).norm() < 8) continue;
      const auto path = test::grid_path(m.inflated, start, goal);
      if (!path) continue;
      const auto corridor = build_corridor(m.inflated, *path);
      if (!corridor) continue;
      FrontEndResult fe;
      fe.status = FrontEndStatus::solved;
      fe.path = *path;
      BackEndRequest req;
      req.map = &m.inflated;
      req.corridor = &*corridor;
      req.frontend = &fe;
      // Five identical solves; the median time resists the other jobs on this machine.
      std::vector<double> runs;
      AltroSolution sol;
      for (int rep = 0; rep < 5; ++rep) {
        sol = AltroBackEnd{AltroOptions{}}.solve(req);
        runs.push_back(sol.result.time_ms);
      }
      std::sort(runs.begin(), runs.end());
      // Between the knots: the Trajectory's distance outside the corridor (union of polytopes).
      double between = 0;
      for (const auto& smp : sol.result.trajectory.sample(0.01)) {
        double best = INFINITY;
        for (const Polytope& poly : corridor->polytopes)
          best = std::min(best, poly.violation(smp.p));
        between = std::max(between, best);
      }
      BackEndResult& r = sol.result;
      r.time_ms = runs[2];
      ++problems;
      solved += r.success();
      iterations += r.iterations;
      ms.push_back(r.time_ms);
      std::printf(
          "%s seed %2d: %-14s %6.2f ms %3d it (%2d bw %2d fw %d AL) viol %.1e goal %.3f m  "
          "T %4.1f s  %zu polytopes  between knots %.3f m\n",
          kind, static_cast<int>(seed), std::string(to_string(r.status)).c_str(), r.time_ms,
          r.iterations, sol.work.backward_passes, sol.work.rollouts, sol.outer_iterations,
          r.max_violation, sol.goal_error, r.trajectory.duration(), corridor->polytopes.size(),
          between);
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%s: %d/%d solved, median %.2f ms, max %.2f ms, mean iterations %.1f\n", kind,
                solved, problems, ms[ms.size() / 2], ms.back(),
                static_cast<double>(iterations) / problems);
  }
}

}  // namespace
}  // namespace mpb
