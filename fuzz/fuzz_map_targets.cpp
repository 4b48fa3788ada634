#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "fuzz_targets.hpp"
#include "mpbench/core/number_list.hpp"
#include "mpbench/map/ecs.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/las.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/octomap_file.hpp"
#include "mpbench/map/point_cloud.hpp"

namespace mpb::fuzz {

AdmissionLimits limits() {
  AdmissionLimits l;
  l.max_grid_cells = 1 << 14;
  l.max_cloud_points = 1 << 14;
  l.max_file_bytes = 1 << 22;
  l.max_maps = 64;
  l.max_trials = 4096;
  l.max_problems_per_map = 16;
  return l;
}

void check(bool ok, const char* property) {
  if (ok) return;
  std::fprintf(stderr, "fuzz property violated: %s\n", property);
  std::abort();
}

void check_error(const Error& e) {
  check(!e.code.empty() && !e.message.empty(), "an error has a code and a message");
}

void rasterize_cloud(std::vector<Eigen::Vector3d> points, const AdmissionLimits& l) {
  check(points.size() <= l.max_cloud_points, "no more points than max_cloud_points");
  for (const auto& p : points) check(p.allFinite(), "every point is finite");
  if (points.empty()) return;
  const size_t n = points.size();
  auto env = environment_from_points(std::move(points), std::nullopt, 0.5, nullptr);
  if (!env) return check_error(env.error());
  if (!admit_map("upload", env->origin, env->size, {0.5, 0.5, 0.5}, l)) return;
  const VoxelMap map = env->rasterize(0.5);
  check(map.occupied_count() >= 1 && map.occupied_count() <= n,
        "a cloud occupies between 1 and its point count of cells");
  const Ecs ecs = compute_ecs(map);
  check(ecs.density > 0 && ecs.density <= 1, "density is in (0, 1]");
}

namespace {

// The upload path: read, build the environment, admit its grids, rasterise, ECS.
void cloud(std::string_view input, const char* format) {
  const AdmissionLimits l = limits();
  auto points = read_cloud_bytes(input, format, l);
  if (!points) return check_error(points.error());
  rasterize_cloud(std::move(*points), l);
}

}  // namespace

void pcd(std::string_view input) {
  cloud(input, "pcd");
}
void ply(std::string_view input) {
  cloud(input, "ply");
}
void xyz(std::string_view input) {
  cloud(input, "xyz");
}

// LAS: the header agrees with what was read, then the points take the upload path.
void las(std::string_view input) {
  const AdmissionLimits l = limits();
  LasReadOptions options;
  options.max_points = l.max_cloud_points;
  options.drop_classes = {7, 18};
  auto cloud = read_las(input, options);
  if (!cloud) return check_error(cloud.error());
  check(read_las_header(input).ok(), "what read_las takes, read_las_header takes");
  check(cloud->header.point_count <= l.max_cloud_points, "no more points than max_cloud_points");
  check(cloud->points.size() + cloud->dropped == cloud->header.point_count,
        "every point is read or dropped");
  if (!cloud->points.empty()) rasterize_cloud(std::move(cloud->points), l);
}

// OctoMap: the same bytes as .bt and as .ot; what parses stays within the limits and its
// boxes are finite and inside the bounds.
void octomap(std::string_view input) {
  const AdmissionLimits l = limits();
  OctomapReadOptions options;
  options.max_leaves = l.max_cloud_points;
  options.min_resolution = l.min_resolution;
  for (const char* format : {"bt", "ot"}) {
    auto tree = read_octomap(input, format, options);
    if (!tree) {
      check_error(tree.error());
      continue;
    }
    check(tree->resolution >= l.min_resolution, "the finest leaf is at least min_resolution");
    check(tree->boxes.occupied.size() + tree->boxes.known_free.size() <= l.max_cloud_points,
          "no more leaves than max_cloud_points");
    for (const auto& b : tree->boxes.occupied)
      check(b.min().allFinite() && b.max().allFinite() && tree->bounds.contains(b),
            "occupied leaves are finite and inside the bounds");
  }
}

void mpmap(std::string_view input) {
  const AdmissionLimits l = limits();
  auto map = decode_mpmap(input, l);
  if (!map) return check_error(map.error());
  check(map->cell_count() <= l.max_grid_cells, "no more cells than max_grid_cells");
  const std::string again = encode_mpmap(*map);
  auto back = decode_mpmap(again, l);
  check(back.ok(), "an encoded map decodes");
  check(back->dims() == map->dims() && back->occupancy() == map->occupancy() &&
            back->origin() == map->origin() && back->resolution() == map->resolution(),
        "decode(encode(map)) is the map");
  check(encode_mpmap(*back) == again, "encoding is deterministic");
  if (admit_map("map", map->origin(), map->size(), {map->resolution(), map->resolution(), 0.3}, l))
    (void)map->inflated(0.3);
}

// Whatever parse_number takes, strtod reads the same value from the same characters, and it
// takes nothing with spaces, hex digits' markers or words.
void numbers(std::string_view input) {
  const std::string text(input.substr(0, 64));
  if (const auto v = parse_number(text)) {
    check(std::isfinite(*v), "a parsed number is finite");
    check(text.find_first_of(" \t\n\r\v\fxXpPnNiI") == std::string::npos,
          "no spaces, hex or words in a number");
    char* end = nullptr;
    const double ref = std::strtod(text.c_str(), &end);
    check(end == text.c_str() + text.size() && ref == *v, "parse_number agrees with strtod");
  }
  if (const auto list = parse_number_list(text))
    check(list->size() == static_cast<size_t>(std::count(text.begin(), text.end(), ',')) + 1,
          "a list has one number per comma-separated part");
  if (const auto seed = parse_unsigned(text, kMaxSeed))
    check(*seed <= kMaxSeed, "seeds are at most 2^53 - 1");
}

}  // namespace mpb::fuzz
