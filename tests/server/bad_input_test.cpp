// Bad input: each a 4xx with a message, the server still up, the database unchanged; and
// writes without a token get 401 when tokens are on.
#include <gtest/gtest.h>

#include <fstream>

#include "db/temp_dir.hpp"
#include "mpbench/db/sqlite.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::ServerProcess;
using testing_support::TempDir;

// Row counts of every table: "unchanged" means all equal.
std::map<std::string, int64_t> fingerprint(const std::string& path) {
  db::Connection c(path);
  std::map<std::string, int64_t> out;
  for (const char* t :
       {"maps", "ecs", "experiments", "problems", "trial_tasks", "trials", "trajectories"}) {
    db::Statement st(c, std::string("SELECT COUNT(*) FROM ") + t);
    st.step();
    out[t] = st.int64(0);
  }
  return out;
}

void expect_error(const httplib::Result& r, int status, const std::string& what) {
  ASSERT_TRUE(r) << what;
  EXPECT_EQ(r->status, status) << what << ": " << r->body;
  auto body = json::parse(r->body, nullptr, false);
  ASSERT_TRUE(body.is_object()) << what << ": " << r->body;
  EXPECT_TRUE(body["error"]["code"].is_string()) << what;
  EXPECT_FALSE(body["error"]["message"].get<std::string>().empty()) << what;
}

TEST(BadInput, EachIsA4xxWithAMessageAndChangesNothing) {
  TempDir dir;
  const std::string db = dir.file("bad.db");
  ServerProcess server(db, {"--max-body-mb", "1"});
  auto c = server.client();
  const auto before = fingerprint(db);
  const auto spec = testing_support::small_spec("bad", 1, 1);
  auto post = [&](const std::string& path, const std::string& body) {
    return c.Post(path.c_str(), body, "application/json");
  };
  auto with = [&](const char* key, json value) {
    json s = spec;
    s[key] = std::move(value);
    return s.dump();
  };

  expect_error(post("/api/experiments", "{\"name\": \"x\", "), 400, "malformed JSON");
  expect_error(post("/api/experiments", "{\"maps\": 1e999}"), 400, "malformed JSON");
  expect_error(post("/api/experiments", "[1,2,3]"), 400, "not an object");
  expect_error(post("/api/experiments", with("colour", "red")), 422, "unknown key");
  expect_error(post("/api/experiments", with("problems_per_map", "two")), 422, "wrong type");
  expect_error(post("/api/experiments", with("problems_per_map", -3)), 422, "negative count");
  json huge = spec;
  huge["maps"][0]["count"] = 100000;
  huge["problems_per_map"] = 1000;
  expect_error(post("/api/experiments", huge.dump()), 422, "huge count");
  expect_error(post("/api/experiments", with("frontends", json::array({"warp"}))), 422,
               "unknown planner");
  json traversal = spec;
  traversal["maps"] = {{{"kind", "file"}, {"files", {"../../etc/passwd"}}}};
  {
    auto r = post("/api/experiments", traversal.dump());
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status / 100, 4) << r->body;
  }
  expect_error(post("/api/maps", R"({"kind":"maze","params":{"size_x":-5}})"), 422, "bad param");
  expect_error(post("/api/maps", R"({"kind":"volcano"})"), 422, "unknown kind");
  expect_error(post("/api/maps", R"({"kind":"maze","resolution":0.0001})"), 422, "resolution");
  expect_error(post("/api/maps", R"({"kind":"maze","bogus":1})"), 422, "unknown map key");
  expect_error(c.Post("/api/maps/upload?format=pcd", "this is not a point cloud at all",
                      "application/octet-stream"),
               422, "garbage point cloud");
  expect_error(c.Post("/api/maps/upload?format=ply", std::string("\x00\x01\x02\x03garbage", 11),
                      "application/octet-stream"),
               422, "garbage ply");
  expect_error(c.Post("/api/maps/upload?format=xyz&crop=1,2,3", "1 2 3\n", "text/plain"), 400,
               "bad crop");
  expect_error(c.Get("/api/experiments/999999"), 404, "nonexistent experiment");
  expect_error(c.Get("/api/experiments/99999999999999999999999"), 404, "id beyond 64 bits");
  expect_error(c.Get("/api/trials/424242"), 404, "nonexistent trial");
  expect_error(c.Get("/api/maps/31337/voxels"), 404, "nonexistent map");
  expect_error(c.Post("/api/experiments/999/cancel", "", "application/json"), 404,
               "cancel nonexistent");
  expect_error(c.Delete("/api/experiments/999"), 404, "delete nonexistent");
  expect_error(c.Get("/api/experiments/1/trials?limit=-1"), 404, "trials of nothing");
  expect_error(c.Get("/api/maps?limit=abc"), 400, "bad limit");
  expect_error(post("/api/experiments", std::string(2u << 20, ' ')), 413, "oversized body");
  // Paths out of the web root: raw and percent-encoded "..".
  for (const char* path : {"/../../etc/passwd", "/%2e%2e/%2e%2e/etc/passwd",
                           "/js/../../../etc/passwd", "/..%2f..%2fetc%2fpasswd"}) {
    auto r = c.Get(path);
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 404) << path;
    EXPECT_EQ(r->body.find("root:"), std::string::npos) << path;
  }

  EXPECT_TRUE(server.alive());
  auto h = c.Get("/api/health");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  EXPECT_EQ(fingerprint(db), before);
}

TEST(Security, WritesWithoutTokenAre401AndPrivateProtectsReads) {
  TempDir dir;
  const std::string tokens = dir.file("tokens");
  std::ofstream(tokens) << "# lab tokens\n  s3cret-one  \nsecond\n";
  {
    ServerProcess server(dir.file("a.db"), {"--token-file", tokens});
    auto c = server.client();
    const std::string spec = testing_support::small_spec("tok", 1, 1).dump();
    expect_error(c.Post("/api/experiments", spec, "application/json"), 401, "no token");
    expect_error(c.Delete("/api/experiments/1"), 401, "delete without token");
    httplib::Headers wrong = {{"Authorization", "Bearer nope"}};
    expect_error(c.Post("/api/experiments", wrong, spec, "application/json"), 401, "wrong token");
    auto open_read = c.Get("/api/experiments");
    ASSERT_TRUE(open_read);
    EXPECT_EQ(open_read->status, 200);  // reads stay public without --private
    httplib::Headers good = {{"Authorization", "Bearer second"}};
    auto ok = c.Post("/api/experiments", good, spec, "application/json");
    ASSERT_TRUE(ok);
    EXPECT_EQ(ok->status, 202) << ok->body;
    const int64_t id = json::parse(ok->body)["id"];
    auto cancel = c.Post(("/api/experiments/" + std::to_string(id) + "/cancel").c_str(), good, "",
                         "application/json");
    ASSERT_TRUE(cancel);
    EXPECT_TRUE(cancel->status == 200 || cancel->status == 409) << cancel->body;
  }
  {
    ServerProcess server(dir.file("b.db"), {"--token-file", tokens, "--private"});
    auto c = server.client();
    expect_error(c.Get("/api/experiments"), 401, "private read");
    auto health = c.Get("/api/health");
    ASSERT_TRUE(health);
    EXPECT_EQ(health->status, 200);
    httplib::Headers good = {{"Authorization", "Bearer s3cret-one"}};
    auto read = c.Get("/api/experiments", good);
    ASSERT_TRUE(read);
    EXPECT_EQ(read->status, 200);
  }
}

}  // namespace
}  // namespace mpb
