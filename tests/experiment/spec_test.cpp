#include "mpbench/experiment/spec.hpp"

#include <gtest/gtest.h>

#include "mpbench/backend/registry.hpp"
#include "mpbench/experiment/map_instance.hpp"
#include "mpbench/frontend/registry.hpp"
#include "mpbench/map/environment.hpp"

namespace mpb {
namespace {

using json = nlohmann::json;

json valid_spec() {
  return {{"name", "t"},
          {"seed", 3},
          {"maps",
           {{{"kind", "maze"}, {"count", 3}, {"params", {{"p", {0.1, 0.5}}}}},
            {{"kind", "obstacle"}, {"count", 2}}}},
          {"problems_per_map", 2},
          {"frontends", {"jps"}},
          {"backends", json::array()}};
}

json with(json j, const std::string& key, json value) {
  j[key] = std::move(value);
  return j;
}

std::string error_of(const json& j) {
  auto r = parse_experiment_spec(j);
  return r ? "" : r.error().message;
}

class SpecTest : public testing::Test {
 protected:
  void SetUp() override {
    if (backend_names().empty()) GTEST_SKIP() << "no back-end registered yet";
  }
  json spec() const { return with(valid_spec(), "backends", json::array({backend_names()[0]})); }
};

TEST_F(SpecTest, ValidSpecParsesAndCountsTrials) {
  auto r = parse_experiment_spec(spec());
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->map_count(), 5);
  EXPECT_EQ(r->trial_count(), 5 * 2 * 1 * 1);
}

TEST_F(SpecTest, CanonicalFormRoundTrips) {
  auto r = parse_experiment_spec(spec());
  ASSERT_TRUE(r.ok());
  auto again = parse_experiment_spec(r->to_json());
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->to_json(), r->to_json());
}

TEST_F(SpecTest, ErrorsNameTheOffendingKey) {
  EXPECT_NE(error_of(with(spec(), "problems_per_mapp", 1)).find("'problems_per_mapp'"),
            std::string::npos);
  EXPECT_NE(error_of(with(spec(), "problems_per_map", -1)).find("problems_per_map"),
            std::string::npos);
  EXPECT_NE(error_of(with(spec(), "frontends", {"jsp"})).find("'jsp'"), std::string::npos);
  json bad_param = spec();
  bad_param["maps"][0]["params"]["pp"] = 0.5;
  EXPECT_NE(error_of(bad_param).find("'pp'"), std::string::npos);
  json bad_range = spec();
  bad_range["maps"][0]["params"]["p"] = {0.6, 0.2};
  EXPECT_NE(error_of(bad_range).find("lo <= hi"), std::string::npos);
  json huge = spec();
  huge["maps"][0]["count"] = 100000000;
  EXPECT_NE(error_of(huge).find("count"), std::string::npos);
  json both = with(with(spec(), "budget_iters", 10), "budget_ms", 5);
  EXPECT_NE(error_of(both).find("not both"), std::string::npos);
  EXPECT_NE(error_of(with(spec(), "robot", {{"v_max", -1}})).find("v_max"), std::string::npos);
  EXPECT_NE(error_of(with(spec(), "frontend_params", {{"jps", {{"nope", 1}}}})).find("'nope'"),
            std::string::npos);
}

TEST_F(SpecTest, RangesAreDrawnPerMapDeterministicallyAndInsideTheRange) {
  auto r = parse_experiment_spec(spec());
  ASSERT_TRUE(r.ok());
  std::set<double> seen;
  for (int m = 0; m < 3; ++m) {
    const json a = draw_map_params(*r, m), b = draw_map_params(*r, m);
    EXPECT_EQ(a, b);
    const double p = a["p"].get<double>();
    EXPECT_GE(p, 0.1);
    EXPECT_LE(p, 0.5);
    seen.insert(p);
  }
  EXPECT_EQ(seen.size(), 3u);  // each map draws its own value
}

// Map sets of kind "db" name map ids; the engine reads them only through the host's loader.
TEST_F(SpecTest, DbMapSetsTakeIdsAndLoadThroughTheHost) {
  json j = spec();
  j["maps"] = json::array({{{"kind", "db"}, {"ids", {4, 2}}}});
  j["min_problem_distance"] = 3.0;
  auto r = parse_experiment_spec(j);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->map_count(), 2);
  EXPECT_EQ(r->maps[0].ids, (std::vector<int64_t>{4, 2}));
  EXPECT_EQ(parse_experiment_spec(r->to_json())->to_json(), r->to_json());

  for (const json& bad : {json{{"kind", "db"}, {"ids", json::array()}},
                          json{{"kind", "db"}, {"ids", {0}}}, json{{"kind", "db"}, {"ids", {"a"}}},
                          json{{"kind", "db"}, {"ids", {1}}, {"params", {{"p", 0.2}}}},
                          json{{"kind", "db"}, {"ids", {1, 2}}, {"count", 3}},
                          json{{"kind", "maze"}, {"ids", {1}}}}) {
    j["maps"] = json::array({bad});
    EXPECT_NE(error_of(j).find("maps[0]"), std::string::npos) << bad.dump();
  }

  // Without a loader the map fails with a message that says what to do.
  auto no_loader = prepare_map(*r, 0);
  ASSERT_FALSE(no_loader.ok());
  EXPECT_NE(no_loader.error().message.find("--db"), std::string::npos);

  // With one, the map is the loaded voxels under the uid the host gave.
  auto env = generate_environment("maze", {{"size_x", 8.0}, {"size_y", 6.0}, {"size_z", 3.0}}, 5);
  ASSERT_TRUE(env.ok());
  const VoxelMap stored = env->rasterize(0.1);
  std::vector<int64_t> asked;
  const StoredMapLoader loader = [&](int64_t id) -> Result<StoredMap> {
    asked.push_back(id);
    if (id != 2) return invalid_argument("no map " + std::to_string(id));
    return StoredMap{stored, "maze-stored-2", {}, {}};
  };
  auto made = prepare_map(*r, 1, loader);
  ASSERT_TRUE(made.ok()) << made.error().message;
  EXPECT_EQ(made->id, "maze-stored-2");
  EXPECT_EQ(made->record.kind, "maze");
  EXPECT_EQ(made->planning.dims(), stored.dims());
  EXPECT_FALSE(made->problems.empty());
  auto missing = prepare_map(*r, 0, loader);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().message, "no map 4");
  EXPECT_EQ(asked, (std::vector<int64_t>{2, 4}));
}

// Issue 14: what a spec asks for is admitted against the limits, in 64 bits, before any map is
// made; a refusal has code "limit_exceeded" and names the limit.
class SpecLimits : public SpecTest {
 protected:
  Error refusal(const json& j, const AdmissionLimits& limits = {}) const {
    auto r = parse_experiment_spec(j, limits);
    EXPECT_FALSE(r.ok()) << j.dump().substr(0, 200);
    return r ? Error{} : r.error();
  }
};

// Item 2's poison pill: radius 9.5e-6 m makes the ECS grid 2^21 x 2^21 x 2^22 cells (2^64, which
// wrapped to 0 and crashed every worker that leased the task).
TEST_F(SpecLimits, Item2_ARadiusThatWrapsTheEcsGridIsRefused) {
  json j = spec();
  j["maps"] = json::array({{{"kind", "maze"},
                            {"count", 1},
                            {"params", {{"size_x", 20}, {"size_y", 20}, {"size_z", 40}}}}});
  j["robot"] = {{"radius", 9.5367431640625e-06}};
  const Error e = refusal(j);
  EXPECT_EQ(e.code, kLimitExceeded);
  EXPECT_NE(e.message.find("ECS grid"), std::string::npos) << e.message;
  // Even with the resolution floor lowered, the 2^64 cells are refused, not wrapped.
  AdmissionLimits fine;
  fine.min_resolution = 1e-9;
  const Error cells = refusal(j, fine);
  EXPECT_NE(cells.message.find("2097152 x 2097152 x 4194304"), std::string::npos) << cells.message;
  EXPECT_NE(cells.message.find("max_grid_cells"), std::string::npos);
}

// A real set's maps are crops at its crop size: a sane one is accepted, a 200 m crop at 0.1 m
// (8e9 cells) refused before any scan is read.
TEST_F(SpecLimits, RealSetsAreAdmittedAtTheirCropSize) {
  json j = spec();
  j["maps"] =
      json::array({{{"kind", "real"}, {"source", "scans/city.las"}, {"size", {20, 10, 5}}}});
  auto ok = parse_experiment_spec(j);
  EXPECT_TRUE(ok.ok()) << ok.error().message;
  j["maps"][0]["size"] = {200, 200, 200};
  const Error e = refusal(j);
  EXPECT_EQ(e.code, kLimitExceeded);
  EXPECT_NE(e.message.find("max_grid_cells"), std::string::npos) << e.message;
}

// Item 11: a 200 x 200 x 50 maze at 0.02 m is 2.5e11 cells; a 0.01 m robot radius ~9 GB of ECS.
TEST_F(SpecLimits, Item11_GeneratedMapsAreAdmittedAtTheirLargestBox) {
  json j = spec();
  j["maps"] = json::array({{{"kind", "maze"},
                            {"count", 1},
                            {"params", {{"size_x", 200}, {"size_y", 200}, {"size_z", 50}}}}});
  j["resolution"] = 0.02;
  const Error planning = refusal(j);
  EXPECT_NE(planning.message.find("maps[0]: planning grid"), std::string::npos) << planning.message;
  j["resolution"] = 1.0;
  j["robot"] = {{"radius", 0.01}};
  const Error ecs = refusal(j);
  EXPECT_NE(ecs.message.find("ECS grid"), std::string::npos) << ecs.message;
  // A range is admitted at its top: [20, 200] x [10, 200] x 5 m can make a 200 x 200 x 5 m map,
  // 2000 x 2000 x 50 = 2e8 cells at 0.1 m; [20, 50] x [10, 50] stays below 5e7.
  json ranged = spec();
  ranged["maps"][0]["params"]["size_x"] = {20, 200};
  ranged["maps"][0]["params"]["size_y"] = {10, 200};
  EXPECT_NE(refusal(ranged).message.find("2000 x 2000 x 50"), std::string::npos);
  ranged["maps"][0]["params"]["size_x"] = {20, 50};
  ranged["maps"][0]["params"]["size_y"] = {10, 50};
  EXPECT_TRUE(parse_experiment_spec(ranged).ok()) << error_of(ranged);
}

// Item 15: 42,950 sets of 100,000 maps wrapped a 32-bit count to a small positive number.
TEST_F(SpecLimits, Item15_MapCountsAreSummedIn64Bits) {
  json j = spec();
  json sets = json::array();
  for (int i = 0; i < 42950; ++i) sets.push_back({{"kind", "maze"}, {"count", 100000}});
  j["maps"] = sets;
  const Error e = refusal(j);
  EXPECT_EQ(e.code, kLimitExceeded);
  EXPECT_NE(e.message.find("max_maps = 100000"), std::string::npos) << e.message;
  // The trial count is a saturating 64-bit product.
  AdmissionLimits many;
  many.max_maps = 2'000'000'000;
  many.max_problems_per_map = 2'000'000'000;
  json k = spec();
  k["maps"] = json::array({{{"kind", "maze"}, {"count", 2000000000}}});
  k["problems_per_map"] = 2000000000;
  const Error trials = refusal(k, many);  // 2e9 x 2e9 x 1 x 1 = 4e18 trials, not wrapped
  EXPECT_NE(trials.message.find("4e+18 exceeds max_trials = 5000000"), std::string::npos)
      << trials.message;
}

TEST_F(SpecLimits, BudgetsProblemsAndSeedsHaveTheirLimits) {
  AdmissionLimits l;
  l.max_budget_ms = 1000;
  l.max_budget_iters = 500;
  l.max_problems_per_map = 3;
  EXPECT_NE(refusal(with(spec(), "budget_ms", 2000), l).message.find("budget_ms"),
            std::string::npos);
  EXPECT_NE(refusal(with(spec(), "budget_iters", 501), l).message.find("budget_iters"),
            std::string::npos);
  EXPECT_NE(refusal(with(spec(), "problems_per_map", 4), l).message.find("problems_per_map"),
            std::string::npos);
  EXPECT_TRUE(parse_experiment_spec(with(spec(), "budget_ms", 1000), l).ok());
  // Seeds above 2^53 - 1 do not survive JSON and JavaScript.
  EXPECT_NE(error_of(with(spec(), "seed", uint64_t{9007199254740992})).find("seed"),
            std::string::npos);
  EXPECT_TRUE(parse_experiment_spec(with(spec(), "seed", uint64_t{9007199254740991})).ok());
  // Inflation in cells: 2 m at 0.02 m is 100 cells, the default limit; 1.5 at 0.01 is refused.
  json fine = with(with(spec(), "resolution", 0.02), "inflation", 2.0);
  fine["maps"] = json::array({{{"kind", "maze"},
                               {"count", 1},
                               {"params", {{"size_x", 4}, {"size_y", 4}, {"size_z", 2}}}}});
  EXPECT_TRUE(parse_experiment_spec(fine).ok()) << error_of(fine);
  AdmissionLimits tight;
  tight.max_inflation_cells = 50;
  EXPECT_NE(refusal(fine, tight).message.find("max_inflation_cells"), std::string::npos);
}

// Stored maps are known only when loaded: prepare_map admits them against the spec's limits.
TEST_F(SpecLimits, StoredMapsAreAdmittedWhenLoaded) {
  json j = spec();
  j["maps"] = json::array({{{"kind", "db"}, {"ids", {1}}}});
  AdmissionLimits small;
  small.max_grid_cells = 10000;
  auto r = parse_experiment_spec(j, small);
  ASSERT_TRUE(r.ok()) << r.error().message;
  const StoredMapLoader loader = [](int64_t) -> Result<StoredMap> {
    return StoredMap{VoxelMap(Eigen::Vector3d::Zero(), 0.5, Eigen::Vector3i(40, 20, 10)), "big", "",
                     ""};
  };
  auto made = prepare_map(*r, 0, loader);  // 20 x 10 x 5 m at 0.1 m: 1e6 cells
  ASSERT_FALSE(made.ok());
  EXPECT_EQ(made.error().code, kLimitExceeded);
  EXPECT_NE(made.error().message.find("max_grid_cells = 10000"), std::string::npos)
      << made.error().message;
}

TEST(SpecText, MalformedJsonIsAnErrorNotAnException) {
  auto r = parse_experiment_spec_text("{\"name\": ");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, "invalid_json");
}

// Found by the spec fuzzer: a number beyond double is nlohmann's out_of_range, not parse_error.
TEST(SpecText, ANumberBeyondDoubleIsAnErrorNotAnException) {
  auto r = parse_experiment_spec_text("{\"name\": \"x\", \"maps\": 1e999}");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, "invalid_json");
  EXPECT_NE(r.error().message.find("number overflow"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace mpb
