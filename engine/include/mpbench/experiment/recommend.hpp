#pragma once
// "Given this environment, which planner pair should I fly?" answered from past results: the k
// maps nearest to the target in ECS space (each ECS component scaled by its spread over the maps
// with results, so density in [0, 0.3] and structure in [0, 1] weigh alike), and every planner
// pair ranked by what it did on those maps. The rank is the Wilson 95 % lower bound of the
// success rate (so 40 of 40 beats 2 of 2), then the mean compute time of its successes.
// The engine sees only aggregated outcomes; the database layer (db/recommend.hpp) supplies them.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace mpb {

// What one pair did on one map, summed over its trials there.
struct MapPairOutcome {
  int64_t map_id = 0;
  std::string map_kind;
  Eigen::Vector3d ecs = Eigen::Vector3d::Zero();  // density, clutter, structure
  std::string frontend, backend;
  int64_t trials = 0, successes = 0, collisions = 0;
  // Sums over the successful trials that report the value, and how many did.
  double compute_ms = 0, duration_s = 0, jerk = 0;
  int64_t compute_n = 0, duration_n = 0, jerk_n = 0;
};

struct NeighbourMap {
  int64_t map_id = 0;
  std::string kind;
  double distance = 0;  // in scaled ECS units
};

struct PairRecommendation {
  std::string frontend, backend;
  int64_t trials = 0, successes = 0, collisions = 0, maps = 0;
  double success_rate = 0, success_lower = 0;  // lower: Wilson score bound at 95 %
  std::optional<double> mean_compute_ms, mean_duration_s, mean_jerk;  // over successes
};

struct Recommendation {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // the per-component spread used
  std::vector<NeighbourMap> neighbours;             // nearest first
  double radius = 0;                                // distance of the farthest neighbour
  std::vector<PairRecommendation> pairs;            // best first
};

// `k` >= 1 maps (fewer when fewer have results). Ties in distance go to the lower map id, so the
// answer does not depend on row order.
Recommendation recommend_pairs(const Eigen::Vector3d& target,
                               const std::vector<MapPairOutcome>& outcomes, int k);

// {"target":{density,clutter,structure},"scale":{...},"k":k,"neighbours":[{map_id,kind,distance}],
//  "radius":r,"pairs":[{frontend,backend,trials,successes,success_rate,success_lower,collisions,
//  maps,mean_compute_ms,mean_duration_s,mean_jerk}]} (docs/api.md); absent means are null.
nlohmann::json to_json(const Recommendation& r, int k);

// The Wilson score interval's lower end for s successes in n trials at z = 1.96; 0 when n = 0.
double wilson_lower(int64_t successes, int64_t trials);

}  // namespace mpb
