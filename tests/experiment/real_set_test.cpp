#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/experiment/spec.hpp"
#include "mpbench/map/mpmap_io.hpp"

namespace mpb {
namespace {

std::string urban_las() {
  const char* env = std::getenv("MPBENCH_SCANS_DIR");
  const std::string path =
      std::string(env && *env ? env : "/var/cache/mpbench/scans") + "/urban.las";
  if (!std::filesystem::is_regular_file(path))
    ADD_FAILURE() << path << " is missing: run scripts/fetch_scans.sh";
  return path;
}

nlohmann::json spec_json(const nlohmann::json& real_set) {
  return {{"name", "real"},
          {"seed", 5},
          {"maps", {real_set}},
          {"frontends", {"jps"}},
          {"backends", {"gcopter"}}};
}

TEST(RealMapSet, SpecKeysAreCheckedAndRoundTrip) {
  const nlohmann::json good = {{"kind", "real"},
                               {"source", "scans/city.las"},
                               {"count", 3},
                               {"size", {20, 10, 5}},
                               {"yaw", true},
                               {"min_density", 0.02},
                               {"drop_classes", {2, 7}}};
  auto spec = parse_experiment_spec(spec_json(good));
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  EXPECT_EQ(spec->map_count(), 3);
  const auto& real = spec->maps[0].real;
  EXPECT_EQ(real.source_file, "scans/city.las");
  EXPECT_TRUE(real.yaw);
  EXPECT_EQ(real.drop_classes, (std::vector<int>{2, 7}));
  // The canonical spec parses to the same set.
  auto again = parse_experiment_spec(spec->to_json());
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->to_json(), spec->to_json());

  auto error_of = [](nlohmann::json set) {
    auto r = parse_experiment_spec(spec_json(set));
    return r.ok() ? std::string("accepted") : r.error().message;
  };
  EXPECT_NE(error_of({{"kind", "real"}, {"count", 2}}).find("'source' is required"),
            std::string::npos);
  EXPECT_NE(error_of({{"kind", "real"}, {"source", "x.laz"}}).find("LAZ"), std::string::npos);
  EXPECT_NE(error_of({{"kind", "real"}, {"source", "x.doc"}}).find("unknown scan extension"),
            std::string::npos);
  EXPECT_NE(error_of({{"kind", "real"}, {"source", "x.las"}, {"size", {20, 10}}}).find("'size'"),
            std::string::npos);
  EXPECT_NE(error_of({{"kind", "real"}, {"source", "x.las"}, {"params", {}}}).find("unknown key"),
            std::string::npos);
  EXPECT_NE(error_of({{"kind", "real"}, {"source", -3}}).find("positive map id"),
            std::string::npos);
  EXPECT_NE(
      error_of({{"kind", "real"}, {"source", "a.bt"}, {"unknown", "maybe"}}).find("'unknown'"),
      std::string::npos);
}

TEST(RealMapSet, MapsAreCropsOfTheScanTheSameInEveryRun) {
  const nlohmann::json set = {{"kind", "real"},
                              {"source", urban_las()},
                              {"count", 3},
                              {"yaw", true},
                              {"min_density", 0.001}};
  auto spec = parse_experiment_spec(spec_json(set));
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  ScanCache cache;
  for (int i = 0; i < 3; ++i) {
    auto a = prepare_map(*spec, i, nullptr, &cache);
    auto b = prepare_map(*spec, i);  // no cache: reads the scan again
    ASSERT_TRUE(a.ok()) << a.error().message;
    ASSERT_TRUE(b.ok()) << b.error().message;
    EXPECT_EQ(a->record.kind, "real");
    EXPECT_EQ(a->id, b->id);
    EXPECT_EQ(a->planning.occupancy(), b->planning.occupancy());
    EXPECT_EQ(a->planning.size(), Eigen::Vector3d(20, 10, 5));
    EXPECT_FALSE(a->problems.empty());  // the crop passed the feasibility filter
    EXPECT_GE(a->ecs.density, 0.001);
    EXPECT_TRUE(a->record.params.contains("crop"));
    EXPECT_EQ(a->record.params["source"], "urban.las");
  }
  EXPECT_NE(prepare_map(*spec, 0)->id, prepare_map(*spec, 1)->id);
}

TEST(RealMapSet, StoredMapSourcesNeedTheDatabaseAndUseItsCloud) {
  const nlohmann::json set = {
      {"kind", "real"}, {"source", 12}, {"count", 1}, {"min_density", 0.001}};
  auto spec = parse_experiment_spec(spec_json(set));
  ASSERT_TRUE(spec.ok()) << spec.error().message;
  auto without = prepare_map(*spec, 0);
  ASSERT_FALSE(without.ok());
  EXPECT_NE(without.error().message.find("needs a results database"), std::string::npos);
  auto bytes = read_file_bytes(urban_las());
  ASSERT_TRUE(bytes.ok());
  StoredMapLoader loader = [&](int64_t id) -> Result<StoredMap> {
    if (id != 12) return invalid_argument("no map " + std::to_string(id));
    return StoredMap{VoxelMap(), "real-api-x", *bytes, "las"};
  };
  auto with = prepare_map(*spec, 0, loader);
  ASSERT_TRUE(with.ok()) << with.error().message;
  EXPECT_EQ(with->record.params["source"], "map 12");
  EXPECT_EQ(with->record.params["format"], "las");
}

}  // namespace
}  // namespace mpb
