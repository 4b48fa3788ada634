#include "mpbench/db/ecs_scatter.hpp"

#include <string>
#include <string_view>

namespace mpb::db {
namespace {

constexpr int64_t kNoUpper = std::numeric_limits<int64_t>::max();

// Pairs per map over the trials with map_id in (after, upper], in map order. The trials come in
// the order of the covering index (map, frontend, backend, success), so a (map, pair) group
// succeeded iff its last row did: one pass, grouped here rather than by a SQL GROUP BY, which
// costs four times the walk (0.23 s against 0.06 s of CPU over 1,000,000 trials).
struct PairCounts {
  int64_t map_id = 0, total = 0, succeeded = 0;
};

std::vector<PairCounts> pair_counts(Connection& c, int64_t experiment_id, int64_t after,
                                    int64_t upper) {
  std::string sql = "SELECT map_id, frontend, backend, success FROM trials WHERE ";
  if (experiment_id != 0) sql += "experiment_id = ?3 AND ";
  sql += "map_id > ?1 AND map_id <= ?2 ORDER BY map_id, frontend, backend, success";
  Statement st(c, sql);
  st.bind(1, after);
  st.bind(2, upper);
  if (experiment_id != 0) st.bind(3, experiment_id);
  std::vector<PairCounts> out;
  std::string frontend, backend;
  bool last_ok = false;
  auto close_group = [&] {
    if (!out.empty() && last_ok) ++out.back().succeeded;
  };
  while (st.step()) {
    const int64_t map_id = st.int64(0);
    const std::string_view fe = st.text_view(1), be = st.text_view(2);
    if (out.empty() || out.back().map_id != map_id) {
      close_group();
      out.push_back({map_id, 1, 0});
      frontend = fe;
      backend = be;
    } else if (fe != frontend || be != backend) {
      close_group();
      ++out.back().total;
      frontend = fe;
      backend = be;
    }
    last_ok = st.int64(3) != 0;
  }
  close_group();
  return out;
}

// The maps of a page (with an ECS; for an experiment, with its trials) in id order.
std::string page_maps_sql(int64_t experiment_id, const std::string& select,
                          const std::string& tail) {
  std::string sql = "SELECT " + select +
                    " FROM maps m JOIN ecs e ON e.map_id = m.id WHERE m.id > ?1 AND m.id <= ?2";
  if (experiment_id != 0)
    sql += " AND EXISTS (SELECT 1 FROM trials t WHERE t.experiment_id = ?3 AND t.map_id = m.id)";
  return sql + " ORDER BY m.id" + tail;
}

}  // namespace

EcsPointPage ecs_points(Connection& c, int64_t experiment_id, int64_t after, int64_t limit) {
  EcsPointPage page;
  int64_t upper = kNoUpper;
  if (limit < kNoUpper) {
    // The page's last map (and whether one follows it): offset limit - 1 of the page's maps.
    Statement st(c, page_maps_sql(experiment_id, "m.id", " LIMIT 2 OFFSET ?4"));
    st.bind(1, after);
    st.bind(2, kNoUpper);
    if (experiment_id != 0) st.bind(3, experiment_id);
    st.bind(4, limit - 1);
    if (st.step()) {
      upper = st.int64(0);
      if (st.step()) page.next_after = upper;
    }
  }
  const std::vector<PairCounts> counts = pair_counts(c, experiment_id, after, upper);
  // For an experiment, its pair counts already name its maps: no EXISTS per map.
  Statement st(c, page_maps_sql(0, "m.id, m.kind, e.density, e.clutter, e.structure", ""));
  st.bind(1, after);
  st.bind(2, upper);
  auto count = counts.begin();
  while (st.step()) {
    const int64_t id = st.int64(0);
    while (count != counts.end() && count->map_id < id) ++count;
    const bool ran = count != counts.end() && count->map_id == id;
    if (experiment_id != 0 && !ran) continue;
    page.maps.push_back({id, st.text(1), st.real(2), st.real(3), st.real(4), ran ? count->total : 0,
                         ran ? count->succeeded : 0});
  }
  return page;
}

nlohmann::json to_json(const EcsPoint& p) {
  return {{"id", p.id},
          {"kind", p.kind},
          {"density", p.density},
          {"clutter", p.clutter},
          {"structure", p.structure},
          {"pairs_total", p.pairs_total},
          {"pairs_succeeded", p.pairs_succeeded}};
}

std::string maps_version(Connection& c) {
  Statement st(c,
               "SELECT (SELECT COUNT(*) FROM maps), (SELECT COALESCE(MAX(id), 0) FROM maps), "
               "(SELECT COUNT(*) FROM ecs)");
  st.step();
  return std::to_string(st.int64(0)) + ":" + std::to_string(st.int64(1)) + ":" +
         std::to_string(st.int64(2));
}

std::string results_and_maps_version(Connection& c) {
  return results_version(c) + "/" + maps_version(c);
}

}  // namespace mpb::db
