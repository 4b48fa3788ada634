#include "mpbench/experiment/map_instance.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "mpbench/core/params.hpp"
#include "mpbench/core/rng.hpp"
#include "mpbench/corridor/corridor.hpp"
#include "mpbench/map/body_clearance.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/problems.hpp"
#include "mpbench/sim/clearance_map.hpp"
#include "mpbench/sim/metrics.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

uint64_t fnv1a(const std::string& text, uint64_t h = 1469598103934665603ull) {
  for (char c : text) h = (h ^ static_cast<uint8_t>(c)) * 1099511628211ull;
  return h;
}

std::string content_id(const std::string& kind, const std::string& content) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(fnv1a(content)));
  return kind + "-" + hex;
}

}  // namespace

MapSlot map_slot(const ExperimentSpec& spec, int map_index) {
  int first = 0;
  for (size_t s = 0; s < spec.maps.size(); ++s) {
    if (map_index < first + spec.maps[s].count) return {s, map_index - first};
    first += spec.maps[s].count;
  }
  throw std::out_of_range("map index " + std::to_string(map_index) + " is beyond the spec");
}

FaceMargins body_faces(const ExperimentSpec& spec) {
  return FaceMargins::floor(spec.inflation);
}

VoxelMap trial_inflated_map(const ExperimentSpec& spec, const VoxelMap& planning) {
  // The floor is an obstacle, inflated as the occupied cells are: a body that touches it has
  // crashed (docs/maps.md, "Keeping the body off the floor").
  return inflated_with_faces(planning, spec.inflation, body_faces(spec));
}

std::vector<Problem> trial_problems(const ExperimentSpec& spec, const VoxelMap& planning,
                                    const VoxelMap& inflated, const MapRecord& record,
                                    uint64_t map_seed) {
  // The robot must fit at start and goal with what the corridor keeps (radius + margin), and
  // both keep the whole inflation from the floor, so the inflated floor never blocks them.
  const BodyClearance body{&planning, spec.robot.radius + CorridorOptions{}.clearance_margin,
                           body_faces(spec)};
  return sample_problems(inflated, record, spec.problems_per_map, derive_seed(map_seed, 11),
                         spec.min_problem_distance, body);
}

uint64_t map_seed(const ExperimentSpec& spec, int map_index) {
  // 53 bits so the seed survives a round trip through JSON numbers and JavaScript.
  return derive_seed(spec.seed, static_cast<uint64_t>(map_index)) >> 11;
}

nlohmann::json draw_map_params(const ExperimentSpec& spec, int map_index) {
  const MapSetSpec& set = spec.maps.at(map_slot(spec, map_index).set);
  json out = json::object();
  auto specs = generator_params(set.kind);
  Rng rng(derive_seed(map_seed(spec, map_index), 7));
  // nlohmann's object iterates in key order, so the draws do not depend on how the spec was
  // written.
  for (const auto& [key, value] : set.params.items()) {
    if (!value.is_array()) {
      out[key] = value;
      continue;
    }
    const double lo = value[0].get<double>(), hi = value[1].get<double>();
    double v = rng.uniform(lo, hi);
    if (specs)
      for (const auto& s : *specs)
        if (s.name == key && s.integer) v = std::round(v);
    out[key] = v;
  }
  return out;
}

MapInstance unavailable_map(const ExperimentSpec& spec, int map_index, std::string error) {
  MapInstance out;
  out.index = map_index;
  const MapSetSpec& set = spec.maps.at(map_slot(spec, map_index).set);
  out.record.kind = set.kind;
  out.record.seed = map_seed(spec, map_index);
  out.id = set.kind + "-unavailable-" + std::to_string(map_index);
  out.error = std::move(error);
  return out;
}

namespace {

// Member `member` of a "real" set: its scan (from the cache when there is one), then the crop
// the map's seed picks.
Result<Environment> real_crop(const ExperimentSpec& spec, const RealSetSpec& real,
                              const StoredMapLoader& load_stored, ScanCache* scans, uint64_t seed) {
  auto load = [&]() -> Result<Scan> {
    if (!real.source_file.empty()) return read_scan_file(real.source_file, real.scan_options());
    if (!load_stored)
      return invalid_argument("a real map set cut from stored map " +
                              std::to_string(real.source_map_id) +
                              " needs a results database: run it on the server, or with "
                              "`mpbench run --db FILE`");
    auto stored = load_stored(real.source_map_id);
    if (!stored) return stored.error();
    return scan_from_stored({std::move(stored->cloud), std::move(stored->cloud_format),
                             real.source_label(), std::move(stored->map)},
                            real.scan_options());
  };
  Result<std::shared_ptr<const Scan>> scan = Error{};
  if (scans) {
    // A file is known by its path and its last change, so an edited scan is read again.
    std::string key = to_json(real).dump();
    if (!real.source_file.empty()) {
      std::error_code ec;
      const auto changed = std::filesystem::last_write_time(real.source_file, ec);
      const auto bytes = std::filesystem::file_size(real.source_file, ec);
      if (!ec)
        key.append("|")
            .append(std::to_string(changed.time_since_epoch().count()))
            .append("|")
            .append(std::to_string(bytes));
    }
    scan = scans->get(key, load);
  } else if (auto loaded = load()) {
    scan = std::make_shared<const Scan>(std::move(*loaded));
  } else {
    scan = loaded.error();
  }
  if (!scan) return scan.error();
  CropSetOptions options;
  options.size = real.size;
  options.yaw = real.yaw;
  options.max_attempts = real.max_attempts;
  options.filter = {real.min_density, spec.robot.radius, spec.resolution, spec.inflation,
                    spec.min_problem_distance};
  auto pick = pick_crop(**scan, options, real_crop_seed(seed));
  if (!pick) return pick.error();
  pick->environment.record.seed = seed;
  return std::move(pick->environment);
}

}  // namespace

Result<MapInstance> prepare_map(const ExperimentSpec& spec, int map_index,
                                const StoredMapLoader& load_stored, ScanCache* scans) {
  if (map_index < 0 || map_index >= spec.map_count())
    return invalid_argument("map index " + std::to_string(map_index) + " is out of range");
  const MapSlot slot = map_slot(spec, map_index);
  const MapSetSpec& set = spec.maps[slot.set];
  const uint64_t seed = map_seed(spec, map_index);

  MapInstance out;
  out.index = map_index;
  Result<Environment> env = Error{};
  std::string identity;
  if (set.kind == "file") {
    const std::string& path = set.files.at(slot.member);
    auto loaded = load_mpmap(path, spec.limits);
    if (!loaded) return loaded.error();
    identity = encode_mpmap(*loaded);
    env = environment_for_map(*loaded);
  } else if (set.kind == "db") {
    const int64_t id = set.ids.at(slot.member);
    if (!load_stored)
      return invalid_argument("map set kind 'db' (map id " + std::to_string(id) +
                              ") needs a results database: run it on the server, or with "
                              "`mpbench run --db FILE`");
    auto stored = load_stored(id);
    if (!stored) return stored.error();
    out.id = stored->uid;
    env = environment_for_map(stored->map);
  } else if (set.kind == "real") {
    env = real_crop(spec, set.real, load_stored, scans, seed);
  } else {
    env = generate_environment(set.kind, draw_map_params(spec, map_index), seed);
  }
  if (!env) return env.error();
  // Stored maps are known only now; generated ones were admitted with the spec. Either way no
  // grid is allocated before it is admitted.
  if (auto admitted = admit_map("map " + std::to_string(map_index), env->origin, env->size,
                                spec.map_grids(), spec.limits);
      !admitted)
    return admitted.error();
  out.record = env->record;
  if (identity.empty())
    identity = out.record.kind + out.record.params.dump() + std::to_string(seed);
  if (out.id.empty())
    out.id = content_id(out.record.kind.empty() ? set.kind : out.record.kind, identity);

  out.planning = env->rasterize(spec.resolution);
  out.inflated = trial_inflated_map(spec, out.planning);
  out.ecs = compute_ecs(env->rasterize(spec.robot.radius));
  out.problems = trial_problems(spec, out.planning, out.inflated, out.record, seed);
  out.clearance = std::make_shared<ClearanceMap>(out.planning);
  return out;
}

}  // namespace mpb
