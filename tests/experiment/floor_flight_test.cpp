// Regression for the flights that skimmed the floor (issue 11, docs/maps.md "Keeping the body
// off the floor"): map 1384 of the paper-scale run (docs/maps-faces/obstacle600.json: 1,200 tiny
// mazes, then the default obstacle set, so map 1384 has the run's seed). JPS + GCOPTER on it
// planned a trajectory down to z = 0.02 m, and the flown path left the map at t = 2.10 s.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/experiment/trial.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

TEST(FloorFlight, Map1384FliesJpsGcopterWithTheBodyAboveTheFloor) {
  // The paper run's maps up to 1384, with an iteration budget so JPS is load-independent (it
  // finishes in a few thousand expansions either way).
  const json spec_json = {{"name", "floor-1384"},
                          {"seed", 2024},
                          {"maps",
                           {{{"kind", "maze"},
                             {"count", 1200},
                             {"params",
                              {{"size_x", 1},
                               {"size_y", 1},
                               {"size_z", 0.5},
                               {"cell_size", 1},
                               {"wall_thickness", 0.1}}}},
                            {{"kind", "obstacle"}, {"count", 185}}}},
                          {"problems_per_map", 1},
                          {"frontends", {"jps"}},
                          {"backends", {"gcopter"}},
                          {"budget_iters", 10000000}};
  const auto spec = parse_experiment_spec(spec_json);
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  ASSERT_EQ(map_seed(*spec, 1384), 7307371539249507u);
  const auto map = prepare_map(*spec, 1384);
  ASSERT_TRUE(map.ok()) << map.error().message;
  ASSERT_EQ(map->problems.size(), 1u);
  // The run's problem: start 0.64 m above the floor, so the whole inflation keeps it.
  EXPECT_NEAR(map->problems[0].start.z(), 0.6369071950463675, 1e-12);
  EXPECT_NEAR(map->problems[0].goal.x(), 1.0098206585659553, 1e-12);
  // Its planning map blocks the three lowest layers (0.3 m): the floor is an obstacle.
  for (const double z : {0.05, 0.15, 0.25}) EXPECT_TRUE(map->inflated.blocked({8, 5, z}));

  const auto results = run_trial(*spec, *map, {1384, 0, 0});
  ASSERT_EQ(results.size(), 1u);
  const TrialRecord& r = results[0].record;
  EXPECT_TRUE(r.success) << r.failure_stage << ": " << r.failure_reason;
  const double radius = spec->robot.radius;
  const auto& trajectory = results[0].artifacts.trajectory;  // [[t, px, py, pz, ...], ...]
  const auto& flown = results[0].artifacts.flown;            // [[t, px, py, pz], ...]
  ASSERT_GT(trajectory.size(), 10u);
  ASSERT_GT(flown.size(), 10u);
  double planned_low = INFINITY, flown_low = INFINITY;
  for (const auto& s : trajectory) planned_low = std::min(planned_low, s[3].get<double>());
  for (const auto& s : flown) flown_low = std::min(flown_low, s[3].get<double>());
  // Before: planned 0.02 m, flown -5 mm. Now the corridor keeps radius + 1 cm from the floor
  // (GCOPTER may exceed a polytope by its 1 cm tolerance) and the flight stays above the radius.
  EXPECT_GE(planned_low, radius);
  EXPECT_GE(flown_low, radius);
}

}  // namespace
}  // namespace mpb
