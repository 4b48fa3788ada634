#include "mpbench/db/ecs_bins.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

namespace mpb::db {
namespace {

double value_of(const EcsPoint& p, EcsComponent c) {
  switch (c) {
    case EcsComponent::density:
      return p.density;
    case EcsComponent::clutter:
      return p.clutter;
    case EcsComponent::structure:
      return p.structure;
  }
  return 0;
}

struct Range {
  double lo = 0, hi = 1;
};

Range range_of(const std::vector<EcsPoint>& maps, EcsComponent c) {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& m : maps) {
    const double v = value_of(m, c);
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (lo == INFINITY) return {0, 1};
  if (hi > lo) return {lo, hi};
  return {lo - 0.5, lo + 0.5};
}

int bin_of(double v, const Range& r, int n) {
  const double i = std::floor((v - r.lo) / (r.hi - r.lo) * n);
  return static_cast<int>(std::clamp(i, 0.0, static_cast<double>(n - 1)));
}

struct Cell {
  int64_t count = 0, id = 0;
  double density = 0, clutter = 0, structure = 0, pairs_total = 0, pairs_succeeded = 0;
};

}  // namespace

std::optional<EcsComponent> parse_ecs_component(std::string_view name) {
  if (name == "density") return EcsComponent::density;
  if (name == "clutter") return EcsComponent::clutter;
  if (name == "structure") return EcsComponent::structure;
  return std::nullopt;
}

std::string_view ecs_component_name(EcsComponent c) {
  switch (c) {
    case EcsComponent::density:
      return "density";
    case EcsComponent::clutter:
      return "clutter";
    case EcsComponent::structure:
      return "structure";
  }
  return "";
}

EcsGrid default_ecs_grid(size_t axes) {
  if (axes == 3)
    return {{EcsComponent::density, EcsComponent::clutter, EcsComponent::structure}, {12, 8, 8}};
  return {{EcsComponent::density, EcsComponent::clutter}, {24, 12}};
}

nlohmann::json bin_ecs_points(const std::vector<EcsPoint>& maps, const EcsGrid& grid) {
  std::vector<Range> ranges;
  for (const EcsComponent a : grid.axes) ranges.push_back(range_of(maps, a));
  // (kind, linear index) -> cell; std::map keeps the documented order.
  std::map<std::pair<std::string, int64_t>, Cell> cells;
  std::map<std::string, int64_t> kinds;
  int64_t unplaced = 0;
  for (const auto& m : maps) {
    int64_t index = 0;
    bool placed = true;
    for (size_t a = 0; a < grid.axes.size(); ++a) {
      const double v = value_of(m, grid.axes[a]);
      if (!std::isfinite(v)) placed = false;
      index = index * grid.bins[a] + (placed ? bin_of(v, ranges[a], grid.bins[a]) : 0);
    }
    if (!placed) {
      ++unplaced;
      continue;
    }
    ++kinds[m.kind];
    Cell& c = cells[{m.kind, index}];
    c.id = c.count == 0 ? m.id : std::min(c.id, m.id);
    ++c.count;
    c.density += m.density;
    c.clutter += m.clutter;
    c.structure += m.structure;
    c.pairs_total += static_cast<double>(m.pairs_total);
    c.pairs_succeeded += static_cast<double>(m.pairs_succeeded);
  }
  nlohmann::json axes = nlohmann::json::array(), json_ranges = nlohmann::json::array();
  for (size_t a = 0; a < grid.axes.size(); ++a) {
    axes.push_back(ecs_component_name(grid.axes[a]));
    json_ranges.push_back({ranges[a].lo, ranges[a].hi});
  }
  nlohmann::json out_cells = nlohmann::json::array();
  for (const auto& [key, c] : cells) {
    int64_t rest = key.second;
    std::vector<int64_t> idx(grid.axes.size());
    for (size_t a = grid.axes.size(); a-- > 0;) {
      idx[a] = rest % grid.bins[a];
      rest /= grid.bins[a];
    }
    const double n = static_cast<double>(c.count);
    out_cells.push_back({{"kind", key.first},
                         {"index", idx},
                         {"count", c.count},
                         {"id", c.id},
                         {"density", c.density / n},
                         {"clutter", c.clutter / n},
                         {"structure", c.structure / n},
                         {"pairs_total", c.pairs_total / n},
                         {"pairs_succeeded", c.pairs_succeeded / n}});
  }
  return {{"binned", true},
          {"maps_total", static_cast<int64_t>(maps.size())},
          {"unplaced", unplaced},
          {"kinds", kinds},
          {"grid", {{"axes", axes}, {"bins", grid.bins}, {"ranges", json_ranges}}},
          {"cells", std::move(out_cells)}};
}

}  // namespace mpb::db
