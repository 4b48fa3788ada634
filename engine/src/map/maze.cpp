#include "mpbench/map/maze.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

namespace mpb {
namespace {

// Union-find with path halving; the cell count is small (50 by default).
struct DisjointSets {
  explicit DisjointSets(int n) : parent(static_cast<size_t>(n)) {
    std::iota(parent.begin(), parent.end(), 0);
  }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  bool unite(int x, int y) {
    x = find(x);
    y = find(y);
    if (x == y) return false;
    parent[x] = y;
    return true;
  }
  std::vector<int> parent;
};

}  // namespace

MazeLayout build_maze_layout(int nx, int ny, double p, Rng& rng) {
  MazeLayout m;
  m.nx = nx;
  m.ny = ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      m.a.push_back(i + nx * j);
      m.b.push_back(i + 1 + nx * j);
    }
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.a.push_back(i + nx * j);
      m.b.push_back(i + nx * (j + 1));
    }
  const int walls = m.wall_count();
  m.standing.assign(static_cast<size_t>(walls), true);

  // Kruskal with random weights = the walls in a random order (Fisher-Yates through mpb::Rng).
  std::vector<int> order(static_cast<size_t>(walls));
  std::iota(order.begin(), order.end(), 0);
  for (int k = walls - 1; k > 0; --k)
    std::swap(order[k], order[static_cast<size_t>(rng.uniform_int(0, k))]);
  DisjointSets sets(nx * ny);
  for (int w : order)
    if (sets.unite(m.a[w], m.b[w])) {
      m.standing[w] = false;
      ++m.removed_by_tree;
    }
  // Every wall left standing is deleted with probability p (one draw per standing wall).
  for (int w = 0; w < walls; ++w)
    if (m.standing[w] && rng.bernoulli(p)) {
      m.standing[w] = false;
      ++m.removed_by_p;
    }
  return m;
}

ParamSpecs maze_params() {
  return {
      {"size_x", 20.0, 1.0, 200.0, "m, map extent along x", false, {}},
      {"size_y", 10.0, 1.0, 200.0, "m, map extent along y", false, {}},
      {"size_z", 5.0, 0.5, 50.0, "m, map extent along z", false, {}},
      {"cell_size",
       2.0,
       0.2,
       50.0,
       "m, side of a maze cell (wall centre to wall centre)",
       false,
       {}},
      {"wall_thickness", 0.2, 0.01, 5.0, "m, thickness of every wall", false, {}},
      {"wall_height",
       0.0,
       0.0,
       50.0,
       "m, wall height from the floor; 0 = the full map height",
       false,
       {}},
      {"p", 0.3, 0.0, 1.0, "probability that a wall standing after Kruskal is deleted", false, {}},
  };
}

Result<Environment> generate_maze(const ParamValues& params, uint64_t seed) {
  const Eigen::Vector3d size(params.get("size_x"), params.get("size_y"), params.get("size_z"));
  const double cell = params.get("cell_size");
  const double t = params.get("wall_thickness");
  const double height =
      params.get("wall_height") > 0 ? std::min(params.get("wall_height"), size.z()) : size.z();
  // Cells tile the map exactly: nx = round(size_x / cell_size), at least 1, so the walls of the
  // last column meet the border.
  const int nx = std::max(1, static_cast<int>(std::lround(size.x() / cell)));
  const int ny = std::max(1, static_cast<int>(std::lround(size.y() / cell)));
  const double cx = size.x() / nx, cy = size.y() / ny;
  if (t * 2 >= std::min(cx, cy))
    return invalid_argument("maze: 'wall_thickness' (" + std::to_string(t) +
                            " m) must be below half the cell size (" +
                            std::to_string(std::min(cx, cy)) + " m)");

  Rng rng(seed);
  const MazeLayout layout = build_maze_layout(nx, ny, params.get("p"), rng);

  Environment env;
  env.origin = Eigen::Vector3d::Zero();
  env.size = size;
  Scene scene;
  auto add_box = [&](double x0, double x1, double y0, double y1) {
    WallBox box;
    box.center = Eigen::Vector3d((x0 + x1) / 2, (y0 + y1) / 2, height / 2);
    box.half_extents = Eigen::Vector3d((x1 - x0) / 2, (y1 - y0) / 2, height / 2);
    scene.primitives.push_back(box);
  };
  // Border walls lie inside the box, [0, t) and [size - t, size), so they survive any
  // resolution. Interior walls are centred on the grid lines, and each reaches t / 2 past its
  // ends so that walls meeting at a corner leave no gap.
  add_box(0, t, 0, size.y());
  add_box(size.x() - t, size.x(), 0, size.y());
  add_box(0, size.x(), 0, t);
  add_box(0, size.x(), size.y() - t, size.y());
  for (int w = 0; w < layout.wall_count(); ++w) {
    if (!layout.standing[w]) continue;
    const int i = layout.a[w] % nx, j = layout.a[w] / nx;
    if (layout.b[w] == layout.a[w] + 1) {  // between (i, j) and (i + 1, j): a wall at x = (i+1) cx
      const double x = (i + 1) * cx;
      add_box(x - t / 2, x + t / 2, j * cy - t / 2, (j + 1) * cy + t / 2);
    } else {  // between (i, j) and (i, j + 1): a wall at y = (j + 1) cy
      const double y = (j + 1) * cy;
      add_box(i * cx - t / 2, (i + 1) * cx + t / 2, y - t / 2, y + t / 2);
    }
  }
  env.source = std::move(scene);

  env.record.kind = "maze";
  env.record.params = params.to_json();
  env.record.params["wall_height"] = height;
  env.record.seed = seed;
  // Start in the first cell, goal in the last (the opposite corner), both at mid height.
  Problem fixed;
  fixed.start = Eigen::Vector3d(0.5 * cx, 0.5 * cy, size.z() / 2);
  fixed.goal = Eigen::Vector3d((nx - 0.5) * cx, (ny - 0.5) * cy, size.z() / 2);
  env.record.fixed_problem = fixed;
  return env;
}

}  // namespace mpb
