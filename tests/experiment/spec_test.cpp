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

TEST(SpecText, MalformedJsonIsAnErrorNotAnException) {
  auto r = parse_experiment_spec_text("{\"name\": ");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().code, "invalid_json");
}

}  // namespace
}  // namespace mpb
