#include "mpbench/experiment/recommend.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <tuple>

#include "mpbench/experiment/wilson.hpp"

namespace mpb {

double wilson_lower(int64_t successes, int64_t trials) {
  return trials <= 0 ? 0 : wilson_interval(successes, trials).lower;
}

Recommendation recommend_pairs(const Eigen::Vector3d& target,
                               const std::vector<MapPairOutcome>& outcomes, int k) {
  Recommendation out;
  out.target = target;
  // One entry per map with results.
  std::map<int64_t, const MapPairOutcome*> maps;
  for (const auto& o : outcomes) maps.emplace(o.map_id, &o);
  if (maps.empty()) return out;

  // Scale: the standard deviation of each component over those maps; a component that does not
  // vary (or a single map) keeps unit scale.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (const auto& [id, o] : maps) mean += o->ecs;
  mean /= static_cast<double>(maps.size());
  for (const auto& [id, o] : maps) sq += (o->ecs - mean).cwiseAbs2();
  const Eigen::Vector3d sd = (sq / static_cast<double>(maps.size())).cwiseSqrt();
  for (int i = 0; i < 3; ++i) out.scale[i] = sd[i] > 1e-12 ? sd[i] : 1.0;

  std::vector<NeighbourMap> all;
  for (const auto& [id, o] : maps)
    all.push_back(
        {id, o->map_kind, ((o->ecs - target).array() / out.scale.array()).matrix().norm()});
  std::sort(all.begin(), all.end(), [](const NeighbourMap& a, const NeighbourMap& b) {
    return std::tie(a.distance, a.map_id) < std::tie(b.distance, b.map_id);
  });
  all.resize(std::min(all.size(), static_cast<size_t>(std::max(1, k))));
  out.neighbours = all;
  out.radius = all.back().distance;

  std::set<int64_t> chosen;
  for (const auto& n : out.neighbours) chosen.insert(n.map_id);
  struct Sum {
    MapPairOutcome total;
    int64_t maps = 0;
  };
  std::map<std::pair<std::string, std::string>, Sum> sums;
  for (const auto& o : outcomes) {
    if (!chosen.count(o.map_id)) continue;
    Sum& s = sums[{o.frontend, o.backend}];
    MapPairOutcome& t = s.total;
    ++s.maps;
    t.trials += o.trials;
    t.successes += o.successes;
    t.collisions += o.collisions;
    t.compute_ms += o.compute_ms;
    t.compute_n += o.compute_n;
    t.duration_s += o.duration_s;
    t.duration_n += o.duration_n;
    t.jerk += o.jerk;
    t.jerk_n += o.jerk_n;
  }
  auto mean_of = [](double sum, int64_t n) -> std::optional<double> {
    if (n <= 0) return std::nullopt;
    return sum / static_cast<double>(n);
  };
  for (const auto& [pair, s] : sums) {
    const MapPairOutcome& t = s.total;
    PairRecommendation r;
    r.frontend = pair.first;
    r.backend = pair.second;
    r.trials = t.trials;
    r.successes = t.successes;
    r.collisions = t.collisions;
    r.maps = s.maps;
    r.success_rate = t.trials ? static_cast<double>(t.successes) / t.trials : 0;
    r.success_lower = wilson_lower(t.successes, t.trials);
    r.mean_compute_ms = mean_of(t.compute_ms, t.compute_n);
    r.mean_duration_s = mean_of(t.duration_s, t.duration_n);
    r.mean_jerk = mean_of(t.jerk, t.jerk_n);
    out.pairs.push_back(r);
  }
  const double never = std::numeric_limits<double>::infinity();
  std::sort(out.pairs.begin(), out.pairs.end(),
            [&](const PairRecommendation& a, const PairRecommendation& b) {
              const double ca = a.mean_compute_ms.value_or(never);
              const double cb = b.mean_compute_ms.value_or(never);
              return std::make_tuple(-a.success_lower, ca, a.frontend, a.backend) <
                     std::make_tuple(-b.success_lower, cb, b.frontend, b.backend);
            });
  return out;
}

nlohmann::json to_json(const Recommendation& r, int k) {
  auto ecs = [](const Eigen::Vector3d& v) {
    return nlohmann::json{{"density", v.x()}, {"clutter", v.y()}, {"structure", v.z()}};
  };
  auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  nlohmann::json neighbours = nlohmann::json::array(), pairs = nlohmann::json::array();
  for (const auto& n : r.neighbours)
    neighbours.push_back({{"map_id", n.map_id}, {"kind", n.kind}, {"distance", n.distance}});
  for (const auto& p : r.pairs)
    pairs.push_back({{"frontend", p.frontend},
                     {"backend", p.backend},
                     {"trials", p.trials},
                     {"successes", p.successes},
                     {"success_rate", p.success_rate},
                     {"success_lower", p.success_lower},
                     {"collisions", p.collisions},
                     {"maps", p.maps},
                     {"mean_compute_ms", optional(p.mean_compute_ms)},
                     {"mean_duration_s", optional(p.mean_duration_s)},
                     {"mean_jerk", optional(p.mean_jerk)}});
  return {{"target", ecs(r.target)},  {"scale", ecs(r.scale)}, {"k", k},
          {"neighbours", neighbours}, {"radius", r.radius},    {"pairs", pairs}};
}

}  // namespace mpb
