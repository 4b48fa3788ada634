// `mpbench map gen|import|crops|ecs|info|export|problems`: make, inspect and sample maps
// (docs/maps.md). Bad input exits non-zero with a message on stderr and writes no file.
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/map/ecs.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/map/point_cloud.hpp"
#include "mpbench/map/problems.hpp"
#include "mpbench/map/real_crops.hpp"
#include "mpbench/map/scan.hpp"

namespace mpb::cli {
namespace {

constexpr const char* kMapUsage =
    "usage:\n"
    "  mpbench map gen --kind maze|obstacle --seed S [--param key=value ...] [--resolution R]"
    " --out FILE.mpmap\n"
    "  mpbench map import SCAN.pcd|.ply|.xyz|.las|.bt|.ot [--crop x0,y0,z0,x1,y1,z1]"
    " [--resolution R] [--drop-class C,...] [--unknown free|occupied] --out FILE.mpmap\n"
    "  mpbench map crops SCAN --count N --out-dir DIR [--seed S] [--size 20,10,5] [--yaw]"
    " [--min-density D] [--drop-class C,...] [--unknown free|occupied] [--resolution R]"
    " [--inflation M] [--min-distance D] [--max-attempts K]\n"
    "  mpbench map ecs FILE.mpmap [--radius R] [--json]\n"
    "  mpbench map info FILE.mpmap [--json]\n"
    "  mpbench map export FILE.mpmap --pcd OUT.pcd\n"
    "  mpbench map problems FILE.mpmap --count N [--seed MAP_SEED] [--inflation M] [--radius R]"
    " [--min-distance D] [--json]   (the trials' problems; MAP_SEED defaults to the file's)\n"
    "  mpbench map params --kind maze|obstacle   (the generator's parameters as JSON)";

// The CLI admits what it makes and loads against the default limits (docs/maps.md).
const AdmissionLimits kLimits;

// Failures of the engine: message on stderr, exit status 1.
int fail(const Error& e) {
  std::cerr << "mpbench map: error: " << e.message << "\n";
  return 1;
}

double positive(Args& args, const std::string& name, double fallback) {
  const double v = args.number(name, fallback);
  if (!(v > 0)) throw UsageError("--" + name + " must be positive");
  return v;
}

nlohmann::json vec_json(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

Result<VoxelMap> load(Args& args) {
  const std::string path = args.required_positional("map file (FILE.mpmap)");
  return load_mpmap(path, kLimits);
}

int run_gen(Args& args) {
  const std::string kind = args.required("kind");
  const uint64_t seed = args.seed("seed", 1);
  const nlohmann::json params = args.key_values("param");
  const double resolution = positive(args, "resolution", 0.1);
  const std::string out = args.required("out");
  args.finish();
  auto env = generate_environment(kind, params, seed);
  if (!env) return fail(env.error());
  if (auto s = admit_box("map grid", env->origin, env->size, resolution, kLimits); !s)
    return fail(s.error());
  const VoxelMap map = env->rasterize(resolution);
  if (auto s = save_mpmap(map, out); !s) return fail(s.error());
  std::cout << "wrote " << out << ": " << kind << " seed " << seed << ", " << map.dims().x() << "x"
            << map.dims().y() << "x" << map.dims().z() << " cells at " << resolution << " m, "
            << map.occupied_count() << " occupied\n";
  return 0;
}

// --drop-class 2,7,18 and --unknown free|occupied.
ScanOptions scan_options(Args& args) {
  ScanOptions o;
  if (auto classes = args.option("drop-class"))
    for (double c : parse_numbers(*classes, "--drop-class")) {
      if (c != std::floor(c) || c < 0 || c > 255)
        throw UsageError("--drop-class takes LAS class codes 0..255, got '" + *classes + "'");
      o.drop_classes.push_back(static_cast<int>(c));
    }
  if (auto unknown = args.option("unknown")) {
    if (*unknown != "free" && *unknown != "occupied")
      throw UsageError("--unknown must be free or occupied, got '" + *unknown + "'");
    o.unknown_is_occupied = *unknown == "occupied";
  }
  return o;
}

int run_import(Args& args) {
  const auto crop_values = args.numbers("crop", 6);
  const double resolution = positive(args, "resolution", 0.1);
  const std::string out = args.required("out");
  const ScanOptions options = scan_options(args);
  const std::string path =
      args.required_positional("scan (SCAN.pcd, .ply, .xyz, .las, .bt or .ot)");
  args.finish();
  std::optional<Eigen::AlignedBox3d> crop;
  if (!crop_values.empty())
    crop = Eigen::AlignedBox3d(Eigen::Vector3d(crop_values[0], crop_values[1], crop_values[2]),
                               Eigen::Vector3d(crop_values[3], crop_values[4], crop_values[5]));
  auto scan = read_scan_file(path, options);
  if (!scan) return fail(scan.error());
  auto env = environment_from_scan(*scan, crop, resolution);
  if (!env) return fail(Error{env.error().code, path + ": " + env.error().message});
  if (auto s = admit_box(path + ": map grid", env->origin, env->size, resolution, kLimits); !s)
    return fail(s.error());
  const VoxelMap map = env->rasterize(resolution);
  if (auto s = save_mpmap(map, out); !s) return fail(s.error());
  const auto& params = env->record.params;
  std::cout << "wrote " << out << ": "
            << (params.contains("points") ? params.value("points", 0)
                                          : params.value("occupied_leaves", 0))
            << (params.contains("points") ? " points, " : " occupied octree leaves, ")
            << map.dims().x() << "x" << map.dims().y() << "x" << map.dims().z() << " cells at "
            << resolution << " m, " << map.occupied_count() << " occupied\n";
  return 0;
}

// N crops of one scan as .mpmap files plus crops.json (pose, attempt, ECS of each). Member k
// is the crop an experiment with the same seed makes for map k of a "real" set.
int run_crops(Args& args) {
  const long long count = args.integer("count", -1);
  if (count < 1 || count > 100000) throw UsageError("--count N (1..100000) is required");
  const std::string dir = args.required("out-dir");
  const uint64_t seed = args.seed("seed", 1);
  CropSetOptions options;
  if (auto size = args.numbers("size", 3); !size.empty())
    options.size = {size[0], size[1], size[2]};
  options.yaw = args.flag("yaw");
  options.filter.min_density = args.number("min-density", options.filter.min_density);
  options.filter.resolution = positive(args, "resolution", 0.1);
  options.filter.inflation = args.number("inflation", 0.3);
  options.filter.min_problem_distance = args.number("min-distance", 14.0);
  options.max_attempts = static_cast<int>(args.integer("max-attempts", 200));
  const ScanOptions scan_opts = scan_options(args);
  const std::string path = args.required_positional("scan to crop (SCAN.las, .bt, ...)");
  args.finish();
  if ((options.size.array() <= 0).any()) throw UsageError("--size must be positive");
  if (options.max_attempts < 1) throw UsageError("--max-attempts must be at least 1");
  auto scan = read_scan_file(path, scan_opts);
  if (!scan) return fail(scan.error());
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return fail(Error{"io", "cannot create '" + dir + "': " + ec.message()});
  ExperimentSpec seeds;  // map k's seed as an experiment with this seed derives it
  seeds.seed = seed;
  nlohmann::json index = nlohmann::json::array();
  for (long long k = 0; k < count; ++k) {
    auto pick = pick_crop(*scan, options, real_crop_seed(map_seed(seeds, static_cast<int>(k))));
    if (!pick)
      return fail(
          Error{pick.error().code, "crop " + std::to_string(k) + ": " + pick.error().message});
    char name[32];
    std::snprintf(name, sizeof name, "crop-%03lld.mpmap", k);
    const VoxelMap map = pick->environment.rasterize(options.filter.resolution);
    if (auto s = save_mpmap(map, dir + "/" + name); !s) return fail(s.error());
    index.push_back({{"file", name},
                     {"crop", to_json(pick->pose)},
                     {"attempt", pick->attempt},
                     {"ecs", to_json(pick->ecs)}});
  }
  const nlohmann::json out{
      {"source", scan->name}, {"source_id", scan->content_id}, {"seed", seed}, {"crops", index}};
  if (auto s = write_file_atomic(dir + "/crops.json", out.dump(2) + "\n"); !s)
    return fail(s.error());
  std::cout << "wrote " << count << " crops of " << scan->name << " to " << dir << "\n";
  return 0;
}

int run_ecs(Args& args) {
  const double radius = positive(args, "radius", 0.2);
  const bool json = args.flag("json");
  auto map = load(args);
  args.finish();
  if (!map) return fail(map.error());
  // Generated maps are regenerated so that the ECS grid comes from the scene itself.
  auto computed = ecs_of_map(*map, radius, kLimits);
  if (!computed) return fail(computed.error());
  const Ecs& ecs = *computed;
  if (json) {
    // In the documented key order (nlohmann::json would sort them).
    const nlohmann::ordered_json j{{"density", ecs.density},     {"clutter", ecs.clutter},
                                   {"structure", ecs.structure}, {"radius", ecs.radius},
                                   {"cells", ecs.cells},         {"occupied", ecs.occupied}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "density   " << ecs.density << "\nclutter   " << ecs.clutter << "\nstructure "
              << ecs.structure << "\nradius    " << ecs.radius << " m\ncells     " << ecs.cells
              << "\noccupied  " << ecs.occupied << "\n";
  }
  return 0;
}

int run_info(Args& args) {
  const bool json = args.flag("json");
  auto map = load(args);
  args.finish();
  if (!map) return fail(map.error());
  const nlohmann::json info{{"dims", {map->dims().x(), map->dims().y(), map->dims().z()}},
                            {"resolution", map->resolution()},
                            {"origin", vec_json(map->origin())},
                            {"size", vec_json(map->size())},
                            {"cells", map->cell_count()},
                            {"occupied", map->occupied_count()},
                            {"record", record_to_json(map->record)}};
  std::cout << (json ? info.dump() : info.dump(2)) << "\n";
  return 0;
}

int run_export(Args& args) {
  const std::string out = args.required("pcd");
  auto map = load(args);
  args.finish();
  if (!map) return fail(map.error());
  if (auto s = export_pcd(*map, out); !s) return fail(s.error());
  std::cout << "wrote " << out << ": " << map->occupied_count() << " points\n";
  return 0;
}

// The problems the trials fly on this map (trial_problems, the runner's own sampler): the spec's
// settings, with the flags for inflation, robot radius, minimum distance and the map's seed.
int run_problems(Args& args) {
  const long long count = args.integer("count", -1);
  if (count < 1) throw UsageError("--count N (a positive integer) is required");
  if (auto s = admit_count("--count", "max_problems_per_map", static_cast<uint64_t>(count),
                           kLimits.max_problems_per_map);
      !s)
    return fail(s.error());
  constexpr uint64_t kFileSeed = ~uint64_t{0};  // above any seed --seed accepts (2^53 - 1)
  const uint64_t seed = args.seed("seed", kFileSeed);
  ExperimentSpec spec;
  spec.problems_per_map = static_cast<int>(count);
  spec.inflation = args.number("inflation", spec.inflation);
  if (!(spec.inflation >= 0)) throw UsageError("--inflation must be non-negative");
  spec.robot.radius = args.number("radius", spec.robot.radius);
  if (!(spec.robot.radius >= 0)) throw UsageError("--radius must be non-negative");
  spec.min_problem_distance = args.number("min-distance", spec.min_problem_distance);
  if (!(spec.min_problem_distance >= 0)) throw UsageError("--min-distance must be non-negative");
  args.flag("json");  // the output is always JSON; the flag is accepted for symmetry
  auto map = load(args);
  args.finish();
  if (!map) return fail(map.error());
  if (auto s = admit_map("map", map->origin(), map->size(),
                         {map->resolution(), map->resolution(), spec.inflation}, kLimits);
      !s)
    return fail(s.error());
  const VoxelMap inflated = trial_inflated_map(spec, *map);
  const auto problems = trial_problems(spec, *map, inflated, map->record,
                                       seed == kFileSeed ? map->record.seed : seed);
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const auto& p : problems) {
    nlohmann::ordered_json item;  // start before goal, as documented
    item["start"] = {p.start.x(), p.start.y(), p.start.z()};
    item["goal"] = {p.goal.x(), p.goal.y(), p.goal.z()};
    out.push_back(item);
  }
  std::cout << out.dump() << "\n";
  if (static_cast<long long>(problems.size()) < count)
    std::cerr << "mpbench map problems: found " << problems.size() << " of " << count
              << " connected problems\n";
  return 0;
}

int run_params(Args& args) {
  const std::string kind = args.required("kind");
  args.finish();
  auto specs = generator_params(kind);
  if (!specs) return fail(specs.error());
  std::cout << describe_params(*specs).dump(2) << "\n";
  return 0;
}

}  // namespace
}  // namespace mpb::cli

MPB_COMMAND(map, "maps: gen, import, crops, ecs, info, export, problems") {
  using namespace mpb::cli;
  const auto sub = args.positional();
  if (!sub) throw UsageError(std::string("missing subcommand\n") + kMapUsage);
  if (*sub == "gen") return run_gen(args);
  if (*sub == "import") return run_import(args);
  if (*sub == "crops") return run_crops(args);
  if (*sub == "ecs") return run_ecs(args);
  if (*sub == "info") return run_info(args);
  if (*sub == "export") return run_export(args);
  if (*sub == "problems") return run_problems(args);
  if (*sub == "params") return run_params(args);
  throw UsageError("unknown subcommand '" + *sub + "'\n" + kMapUsage);
}
