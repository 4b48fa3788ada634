// An external mpbench front-end in C++: weighted A* over the voxels of the planning map,
// 26-connected, no corner cutting. It speaks the mpbench planner protocol 1 (docs/planners.md):
// one JSON object per line on stdin, one answer per line on stdout.
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

using nlohmann::json;

struct Grid {
  std::string id;
  std::array<double, 3> origin{};
  double res = 0.1;
  std::array<long, 3> dims{};
  std::vector<uint8_t> occupied;  // x fastest

  long index(long x, long y, long z) const { return x + dims[0] * (y + dims[1] * z); }
  bool inside(long x, long y, long z) const {
    return x >= 0 && y >= 0 && z >= 0 && x < dims[0] && y < dims[1] && z < dims[2];
  }
  bool free(long x, long y, long z) const { return inside(x, y, z) && !occupied[index(x, y, z)]; }
  std::array<long, 3> cell_of(const json& p) const {
    std::array<long, 3> c{};
    for (int k = 0; k < 3; ++k)
      c[k] = static_cast<long>(std::floor((p[k].get<double>() - origin[k]) / res));
    return c;
  }
  json centre(long k) const {
    const long x = k % dims[0], y = (k / dims[0]) % dims[1], z = k / (dims[0] * dims[1]);
    return {origin[0] + (x + 0.5) * res, origin[1] + (y + 0.5) * res, origin[2] + (z + 0.5) * res};
  }
};

Grid read_map(const json& m) {
  Grid g;
  g.id = m.at("map_id");
  g.res = m.at("resolution");
  for (int k = 0; k < 3; ++k) {
    g.origin[k] = m.at("origin")[k];
    g.dims[k] = m.at("dims")[k];
  }
  g.occupied.reserve(static_cast<size_t>(g.dims[0] * g.dims[1] * g.dims[2]));
  bool occ = false;  // runs alternate free, occupied, free, ...
  for (const auto& run : m.at("runs")) {
    g.occupied.insert(g.occupied.end(), run.get<size_t>(), occ ? 1 : 0);
    occ = !occ;
  }
  return g;
}

json plan(const Grid& g, const json& req) {
  const auto started = std::chrono::steady_clock::now();
  const double weight = req.at("params").value("weight", 1.0);
  const json& budget = req.at("budget");
  const double time_ms = budget.at("time_ms");
  const bool by_iterations = !budget.at("iterations").is_null();
  const int64_t max_expansions = by_iterations ? budget.at("iterations").get<int64_t>() : -1;
  auto elapsed_ms = [&] {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started)
        .count();
  };
  json answer{{"type", "result"}, {"id", req.at("id")}, {"path", json::array()}};
  const auto s = g.cell_of(req.at("start")), t = g.cell_of(req.at("goal"));
  if (!g.free(s[0], s[1], s[2]) || !g.free(t[0], t[1], t[2])) {
    answer["status"] = g.free(s[0], s[1], s[2]) ? "goal_in_collision" : "start_in_collision";
    answer["time_ms"] = elapsed_ms();
    answer["expansions"] = 0;
    return answer;
  }
  const long n = g.dims[0] * g.dims[1] * g.dims[2];
  std::vector<float> cost(static_cast<size_t>(n), std::numeric_limits<float>::infinity());
  std::vector<long> parent(static_cast<size_t>(n), -1);
  auto h = [&](long x, long y, long z) {
    const double dx = x - t[0], dy = y - t[1], dz = z - t[2];
    return weight * g.res * std::sqrt(dx * dx + dy * dy + dz * dz);
  };
  using Item = std::pair<double, long>;  // (f, cell)
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const long start = g.index(s[0], s[1], s[2]), goal = g.index(t[0], t[1], t[2]);
  cost[start] = 0;
  open.push({h(s[0], s[1], s[2]), start});
  int64_t expansions = 0;
  std::string status = "no_path";
  while (!open.empty()) {
    const auto [f, k] = open.top();
    open.pop();
    const long x = k % g.dims[0], y = (k / g.dims[0]) % g.dims[1], z = k / (g.dims[0] * g.dims[1]);
    if (f > cost[k] + h(x, y, z) + 1e-9) continue;  // a stale entry
    if (k == goal) {
      status = "solved";
      break;
    }
    ++expansions;
    if ((by_iterations && expansions > max_expansions) ||
        (!by_iterations && expansions % 1024 == 0 && elapsed_ms() > time_ms)) {
      status = "timeout";
      break;
    }
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (!dx && !dy && !dz) continue;
          // No corner cutting: every cell of the move's 2x2x2 box is free, so the straight
          // segment between the two centres crosses free cells only.
          bool ok = true;
          for (int a = 0; a <= std::abs(dx) && ok; ++a)
            for (int b = 0; b <= std::abs(dy) && ok; ++b)
              for (int c = 0; c <= std::abs(dz) && ok; ++c)
                ok = g.free(x + a * dx, y + b * dy, z + c * dz);
          if (!ok) continue;
          const long m = g.index(x + dx, y + dy, z + dz);
          const float step = static_cast<float>(g.res * std::sqrt(dx * dx + dy * dy + dz * dz));
          if (cost[k] + step >= cost[m]) continue;
          cost[m] = cost[k] + step;
          parent[m] = k;
          open.push({cost[m] + h(x + dx, y + dy, z + dz), m});
        }
  }
  answer["status"] = status;
  answer["expansions"] = expansions;
  if (status == "solved") {
    std::vector<long> cells;
    for (long k = goal; k != -1; k = parent[k]) cells.push_back(k);
    std::reverse(cells.begin(), cells.end());
    // The start, its cell's centre, the centres where the direction changes (collinear ones add
    // nothing), the goal cell's centre and the goal: every leg stays in free cells.
    json path = json::array({req.at("start"), g.centre(cells.front())});
    for (size_t i = 1; i + 1 < cells.size(); ++i)
      if (cells[i] - cells[i - 1] != cells[i + 1] - cells[i]) path.push_back(g.centre(cells[i]));
    if (cells.size() > 1) path.push_back(g.centre(cells.back()));
    path.push_back(req.at("goal"));
    answer["path"] = path;
  }
  answer["time_ms"] = elapsed_ms();
  return answer;
}

int main() {
  std::ios::sync_with_stdio(false);
  Grid grid;
  std::string line;
  while (std::getline(std::cin, line)) {
    const json msg = json::parse(line);
    const std::string type = msg.at("type");
    json answer;
    if (type == "hello")
      answer = {{"type", "hello"}, {"protocol", 1}, {"name", "grid_astar"}};
    else if (type == "map") {
      grid = read_map(msg);
      answer = {{"type", "map_ok"}, {"map_id", grid.id}};
    } else if (type == "plan")
      answer = plan(grid, msg);
    else
      continue;  // a message of a later protocol version: not for us
    std::cout << answer.dump() << "\n" << std::flush;
  }
}
