// `mpbench import` is idempotent; maps are generated and uploaded through the API; static
// paths and MIME types.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "db/temp_dir.hpp"
#include "mpbench/db/database.hpp"
#include "mpbench/db/experiments.hpp"
#include "mpbench/db/maps.hpp"
#include "mpbench/map/environment.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "mpbench/server/static_files.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::ServerProcess;
using testing_support::TempDir;

json line(int problem, const std::string& backend) {
  return {{"experiment", "imported"},
          {"map_uid", "maze-00ff"},
          {"map_kind", "maze"},
          {"map_params", {{"p", 0.3}}},
          {"map_seed", 3},
          {"map_index", 0},
          {"ecs", {{"density", 0.1}, {"clutter", 0.2}, {"structure", 0.3}}},
          {"problem_index", problem},
          {"frontend", "jps"},
          {"backend", backend},
          {"seed", 11 + problem},
          {"frontend_success", true},
          {"success", backend == "gcopter"},
          {"frontend_ms", 2.0}};
}

int64_t count(const std::string& db, const char* table) {
  db::Database d(db);
  return d.read([&](db::Connection& c) {
    db::Statement st(c, std::string("SELECT COUNT(*) FROM ") + table);
    st.step();
    return st.int64(0);
  });
}

TEST(Import, TwiceAddsNothingAndCreatesADoneExperiment) {
  TempDir dir;
  const std::string jsonl = dir.file("results.jsonl"), db = dir.file("lab.db");
  {
    std::ofstream out(jsonl);
    for (int p = 0; p < 3; ++p)
      for (const char* be : {"gcopter", "altro"}) out << line(p, be).dump() << "\n";
  }
  const std::string cmd = std::string(MPBENCH_BINARY) + " import " + jsonl + " --db " + db + " > " +
                          dir.file("log") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(count(db, "trials"), 6);
  EXPECT_EQ(count(db, "maps"), 1);
  EXPECT_EQ(count(db, "experiments"), 1);
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(count(db, "trials"), 6);
  EXPECT_EQ(count(db, "maps"), 1);
  EXPECT_EQ(count(db, "experiments"), 1);
  db::Database d(db);
  auto e = d.read([](db::Connection& c) { return db::get_experiment(c, 1); });
  ASSERT_TRUE(e);
  EXPECT_EQ(e->name, "imported");
  EXPECT_EQ(e->status, "done");
  EXPECT_EQ(e->done_trials, 6);
  auto m = d.read([](db::Connection& c) { return db::get_map(c, 1); });
  ASSERT_TRUE(m && m->ecs);
  EXPECT_DOUBLE_EQ(m->ecs->clutter, 0.2);
  // A malformed file is refused whole.
  std::ofstream(dir.file("bad.jsonl")) << line(9, "gcopter").dump() << "\n{not json\n";
  const std::string bad = std::string(MPBENCH_BINARY) + " import " + dir.file("bad.jsonl") +
                          " --db " + db + " > " + dir.file("log2") + " 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_EQ(count(db, "trials"), 6);
}

// A cluster's results are first class: two shards run with --artifacts, imported into the
// server's database, give trials with their artifacts, and maps the viewer can draw (voxels
// regenerated from the record, equal to the generator's own) whose pages show their size.
TEST(Import, ShardsWithArtifactsGiveTrialsAndMapsLikeTheServersOwn) {
  TempDir dir;
  const std::string bin = MPBENCH_BINARY;
  const json spec = {{"name", "cluster"},
                     {"seed", 4},
                     {"maps",
                      {{{"kind", "maze"},
                        {"count", 2},
                        {"params", {{"size_x", 8}, {"size_y", 6}, {"size_z", 2}}}}}},
                     {"frontends", {"jps"}},
                     {"backends", {"gcopter"}},
                     {"min_problem_distance", 3.0},
                     {"budget_iters", 20000}};
  std::ofstream(dir.file("spec.json")) << spec.dump();
  for (const char* shard : {"1/2", "2/2"}) {
    const std::string out = dir.file(std::string("shard") + shard[0] + ".jsonl");
    const std::string cmd = bin + " run " + dir.file("spec.json") + " --shard " + shard +
                            " --artifacts --quiet --out " + out;
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  const std::string db = dir.file("lab.db");
  const std::string import = bin + " import " + dir.file("shard1.jsonl") + " " +
                             dir.file("shard2.jsonl") + " --db " + db + " > " + dir.file("log");
  ASSERT_EQ(std::system(import.c_str()), 0);

  ServerProcess server(db);
  auto c = server.client();
  const json experiments = testing_support::body_json(c.Get("/api/experiments"));
  ASSERT_EQ(experiments["experiments"].size(), 1u);
  const int64_t id = experiments["experiments"][0]["id"];
  const auto trials = testing_support::all_trials(c, id);
  ASSERT_EQ(trials.size(), 2u);
  for (const auto& t : trials) {
    const json one = testing_support::body_json(
        c.Get(("/api/trials/" + std::to_string(t["id"].get<int64_t>())).c_str()));
    ASSERT_TRUE(one["artifacts"].is_object()) << one.dump().substr(0, 300);
    if (one["frontend_success"] == true) {
      EXPECT_FALSE(one["artifacts"]["frontend_path"].empty());
    }
    if (one["success"] == true) {
      EXPECT_FALSE(one["artifacts"]["trajectory"].empty());
    }

    const std::string map = "/api/maps/" + std::to_string(t["map_id"].get<int64_t>());
    const json m = testing_support::body_json(c.Get(map.c_str()));
    EXPECT_EQ(m["has_voxels"], true);
    EXPECT_EQ(m["size"], t["map_size"]) << "the map page shows the size the runner used";
    EXPECT_GT(m["dims"][0].get<int>(), 0);
    auto voxels = c.Get((map + "/voxels").c_str());
    ASSERT_TRUE(voxels);
    ASSERT_EQ(voxels->status, 200) << voxels->body;
    // The same occupied cells as the generator gives for the record.
    auto env = generate_environment("maze", t["map_params"], t["map_seed"].get<uint64_t>());
    ASSERT_TRUE(env.ok());
    const VoxelMap grid = env->rasterize(t["resolution"].get<double>());
    size_t occupied = 0;
    for (auto o : grid.occupancy()) occupied += o != 0;
    EXPECT_EQ(json::parse(voxels->body)["occupied"].size(), occupied);
  }
  // And an experiment on an imported map runs as on a map made by the server.
  const json on_imported = {
      {"name", "on-imported"},       {"maps", {{{"kind", "db"}, {"ids", {trials[0]["map_id"]}}}}},
      {"frontends", {"jps"}},        {"backends", {"gcopter"}},
      {"min_problem_distance", 3.0}, {"budget_iters", 20000}};
  auto posted = c.Post("/api/experiments", on_imported.dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 202) << posted->body;
  const int64_t run = json::parse(posted->body)["id"];
  EXPECT_EQ(testing_support::wait_final(c, run)["status"], "done");
  const auto ran = testing_support::all_trials(c, run);
  ASSERT_EQ(ran.size(), 1u);
  EXPECT_EQ(ran[0]["map_id"], trials[0]["map_id"]);
  EXPECT_EQ(ran[0]["failure_stage"] == "map", false) << ran[0]["failure_reason"];
}

TEST(Maps, GenerateAndUploadThroughTheApi) {
  TempDir dir;
  ServerProcess server(dir.file("maps.db"));
  auto c = server.client();
  auto r = c.Post(
      "/api/maps",
      R"({"kind":"maze","seed":4,"params":{"size_x":8,"size_y":6,"size_z":2},"resolution":0.2})",
      "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 201) << r->body;
  auto m = json::parse(r->body);
  EXPECT_EQ(m["kind"], "maze");
  EXPECT_TRUE(m["ecs"].is_object());
  EXPECT_EQ(m["dims"], json({40, 30, 10}));
  // Same request, same map: stored once.
  auto again = c.Post(
      "/api/maps",
      R"({"kind":"maze","seed":4,"params":{"size_x":8,"size_y":6,"size_z":2},"resolution":0.2})",
      "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(json::parse(again->body)["id"], m["id"]);

  std::string cloud;
  for (int i = 0; i < 50; ++i)
    cloud += std::to_string(i * 0.1) + " " + std::to_string(1.0) + " " + std::to_string(0.5) + "\n";
  auto up = c.Post("/api/maps/upload?format=xyz&resolution=0.1&name=wall&crop=0,0,0,5,2,1", cloud,
                   "text/plain");
  ASSERT_TRUE(up);
  ASSERT_EQ(up->status, 201) << up->body;
  auto u = json::parse(up->body);
  EXPECT_EQ(u["kind"], "real");
  EXPECT_EQ(u["name"], "wall");
  auto voxels = testing_support::body_json(
      c.Get(("/api/maps/" + std::to_string(u["id"].get<int64_t>()) + "/voxels").c_str()));
  EXPECT_FALSE(voxels["occupied"].empty());
  auto list = testing_support::body_json(c.Get("/api/maps?kind=real"));
  EXPECT_EQ(list["total"], 1);
  // Oldest first by default; newest first on request (the upload before the generated maze).
  auto oldest = testing_support::body_json(c.Get("/api/maps"));
  auto newest = testing_support::body_json(c.Get("/api/maps?order=newest&limit=1"));
  ASSERT_EQ(oldest["maps"].size(), 2u);
  EXPECT_EQ(oldest["maps"][0]["id"], m["id"]);
  ASSERT_EQ(newest["maps"].size(), 1u);
  EXPECT_EQ(newest["maps"][0]["id"], u["id"]);
  EXPECT_EQ(newest["total"], 2);
  EXPECT_EQ(c.Get("/api/maps?order=random")->status, 400);
  // SIGINT (Ctrl-C) shuts down cleanly: exit status 0.
  EXPECT_EQ(server.stop(SIGINT), 0);
}

// An uploaded point cloud and a generated map, used by an experiment through {"kind":"db"}: the
// trials link to those rows (no copies are stored), and an id with no voxels is a 422 that
// queues nothing.
TEST(Maps, ExperimentsRunOnMapsStoredInTheDatabase) {
  TempDir dir;
  const std::string db = dir.file("stored.db");
  ServerProcess server(db);
  auto c = server.client();
  auto generated = testing_support::body_json(c.Post(
      "/api/maps",
      R"({"kind":"maze","seed":9,"params":{"size_x":10,"size_y":6,"size_z":3},"resolution":0.1})",
      "application/json"));
  // A real map: a 10 x 6 m floor plan with one wall across it, from a point cloud.
  std::string cloud;
  for (int i = 0; i <= 100; ++i)
    for (int k = 0; k <= 30; ++k) {
      cloud += std::to_string(0.1 * i) + " 0 " + std::to_string(0.1 * k) + "\n";  // bounding walls
      cloud += std::to_string(0.1 * i) + " 6 " + std::to_string(0.1 * k) + "\n";
    }
  for (int j = 0; j <= 40; ++j)
    for (int k = 0; k <= 30; ++k)
      cloud += "5 " + std::to_string(0.1 * j) + " " + std::to_string(0.1 * k) + "\n";
  auto up = c.Post("/api/maps/upload?format=xyz&resolution=0.1&name=hall", cloud, "text/plain");
  ASSERT_TRUE(up);
  ASSERT_EQ(up->status, 201) << up->body;
  const int64_t real_id = json::parse(up->body)["id"], maze_id = generated["id"];
  const int64_t maps_before = count(db, "maps");

  json spec = testing_support::small_spec("stored", 1, 2);
  spec["maps"] = json::array({{{"kind", "db"}, {"ids", {maze_id, real_id}}}});
  auto r = c.Post("/api/experiments", spec.dump(), "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const int64_t id = json::parse(r->body)["id"];
  auto e = testing_support::wait_final(c, id);
  ASSERT_EQ(e["status"], "done") << e.dump();
  EXPECT_EQ(e["spec"]["maps"][0]["ids"], json({maze_id, real_id}));
  const auto trials = testing_support::all_trials(c, id);
  ASSERT_EQ(trials.size(), 4u);  // 2 maps x 2 problems x jps x gcopter
  std::set<int64_t> linked;
  for (const auto& t : trials) {
    linked.insert(t["map_id"].get<int64_t>());
    EXPECT_TRUE(t["frontend_success"].get<bool>()) << t.dump();
  }
  EXPECT_EQ(linked, (std::set<int64_t>{maze_id, real_id}));
  for (const auto& t : trials)  // workers commit in any order: check by the linked map
    EXPECT_EQ(t["map_kind"], t["map_id"] == real_id ? "real" : "maze") << t.dump();
  EXPECT_EQ(count(db, "maps"), maps_before);

  spec["maps"][0]["ids"] = {maze_id, 999};
  auto bad = c.Post("/api/experiments", spec.dump(), "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 422);
  EXPECT_NE(bad->body.find("no map 999"), std::string::npos) << bad->body;
  spec["maps"][0]["ids"] = json::array();
  bad = c.Post("/api/experiments", spec.dump(), "application/json");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 422);
  EXPECT_EQ(count(db, "experiments"), 1);
}

// The CLI runs the same specs against a lab database file: `mpbench run --db`.
TEST(RunCli, DbMapSetsReadTheDatabaseGivenWithDb) {
  TempDir dir;
  const std::string db_file = dir.file("lab.db");
  int64_t map_id = 0;
  std::string uid;
  {
    db::Database database(db_file);
    auto env = generate_environment("maze", {{"size_x", 8.0}, {"size_y", 6.0}, {"size_z", 3.0}}, 3);
    ASSERT_TRUE(env.ok());
    const VoxelMap map = env->rasterize(0.1);
    db::MapRow row;
    row.uid = uid = "maze-cli-test";
    row.kind = "maze";
    row.resolution = 0.1;
    row.encoding = "mpmap";
    row.data = encode_mpmap(map);
    map_id = database.write([&](db::Connection& c) { return db::upsert_map(c, row); });
  }
  json spec = testing_support::small_spec("cli", 1, 1);
  spec["maps"] = json::array({{{"kind", "db"}, {"ids", {map_id}}}});
  std::ofstream(dir.file("spec.json")) << spec.dump();
  const std::string run = std::string(MPBENCH_BINARY) + " run " + dir.file("spec.json") +
                          " --quiet --out " + dir.file("out.jsonl");
  // Without --db: a clear error, nothing written.
  EXPECT_NE(std::system((run + " 2> " + dir.file("err")).c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("out.jsonl")));
  std::ifstream err(dir.file("err"));
  const std::string message((std::istreambuf_iterator<char>(err)), {});
  EXPECT_NE(message.find("--db"), std::string::npos) << message;
  // An id the database does not hold: named, non-zero.
  json missing = spec;
  missing["maps"][0]["ids"] = {map_id + 5};
  std::ofstream(dir.file("missing.json")) << missing.dump();
  EXPECT_NE(
      std::system((std::string(MPBENCH_BINARY) + " run " + dir.file("missing.json") + " --db " +
                   db_file + " --out " + dir.file("m.jsonl") + " 2> " + dir.file("err2"))
                      .c_str()),
      0);
  EXPECT_FALSE(std::filesystem::exists(dir.file("m.jsonl")));

  ASSERT_EQ(std::system((run + " --db " + db_file + " 2> " + dir.file("err3")).c_str()), 0);
  std::ifstream in(dir.file("out.jsonl"));
  std::string text;
  int lines = 0;
  while (std::getline(in, text)) {
    const json line = json::parse(text);
    EXPECT_EQ(line["map_uid"], uid);
    EXPECT_EQ(line["map_kind"], "maze");
    ++lines;
  }
  EXPECT_EQ(lines, 1);
}

TEST(StaticFiles, MimeTypesAndTraversal) {
  using server::mime_type;
  EXPECT_EQ(mime_type("a/app.js").rfind("text/javascript", 0), 0u);
  EXPECT_EQ(mime_type("three.module.mjs").rfind("text/javascript", 0), 0u);
  EXPECT_EQ(mime_type("x.CSS").rfind("text/css", 0), 0u);
  EXPECT_EQ(mime_type("x.wasm"), "application/wasm");
  EXPECT_EQ(mime_type("x.svg"), "image/svg+xml");
  EXPECT_EQ(mime_type("x.png"), "image/png");
  EXPECT_EQ(mime_type("x.json"), "application/json");
  EXPECT_EQ(mime_type("x.bin"), "application/octet-stream");

  TempDir dir;
  std::filesystem::create_directories(dir.path() / "web" / "node_modules" / "three");
  std::ofstream(dir.file("web/index.html")) << "<html></html>";
  std::ofstream(dir.file("web/node_modules/three/three.module.js")) << "export {}";
  std::ofstream(dir.file("secret.txt")) << "no";
  const auto root = dir.path() / "web";
  using server::resolve_static_path;
  EXPECT_EQ(resolve_static_path(root, "/"), root / "index.html");
  EXPECT_EQ(resolve_static_path(root, "/node_modules/three/three.module.js"),
            root / "node_modules" / "three" / "three.module.js");
  EXPECT_FALSE(resolve_static_path(root, "/../secret.txt"));
  EXPECT_FALSE(resolve_static_path(root, "/node_modules/../../secret.txt"));
  EXPECT_FALSE(resolve_static_path(root, "/..\\secret.txt"));
  EXPECT_FALSE(resolve_static_path(root, "/missing.js"));
  EXPECT_FALSE(resolve_static_path(root, "relative"));
}

}  // namespace
}  // namespace mpb

namespace mpb {
namespace {

TEST(Queue, CancelStopsRemainingTasksAndDeleteRemovesEverything) {
  TempDir dir;
  const std::string db = dir.file("q.db");
  ServerProcess server(db, {}, 1);
  auto c = server.client();
  auto r = c.Post("/api/experiments", testing_support::small_spec("cancel", 6, 3).dump(),
                  "application/json");
  ASSERT_TRUE(r);
  const int64_t id = json::parse(r->body)["id"];
  const std::string path = "/api/experiments/" + std::to_string(id);
  auto cancelled = c.Post((path + "/cancel").c_str(), "", "application/json");
  ASSERT_TRUE(cancelled);
  ASSERT_EQ(cancelled->status, 200) << cancelled->body;
  EXPECT_EQ(json::parse(cancelled->body)["status"], "cancelled");
  // Whatever was in flight is dropped; nothing new starts. Wait for the state that shows it (no
  // worker busy), not for a fixed time: a worker that ignored the cancel would stay busy until
  // every task was done, and the progress check below would see done == total.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(600);
  while (std::chrono::steady_clock::now() < deadline &&
         testing_support::body_json(c.Get("/api/health"))["busy_workers"].get<int>() > 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(testing_support::body_json(c.Get("/api/health"))["busy_workers"], 0);
  auto e = testing_support::body_json(c.Get(path.c_str()));
  EXPECT_EQ(e["status"], "cancelled");
  EXPECT_LT(e["progress"]["done"].get<int>(), e["progress"]["total"].get<int>());
  auto again = c.Post((path + "/cancel").c_str(), "", "application/json");
  ASSERT_TRUE(again);
  EXPECT_EQ(again->status, 409);
  auto del = c.Delete(path.c_str());
  ASSERT_TRUE(del);
  EXPECT_EQ(del->status, 204);
  EXPECT_EQ(c.Get(path.c_str())->status, 404);
  EXPECT_EQ(count(db, "trial_tasks"), 0);
  EXPECT_EQ(count(db, "trials"), 0);
}

}  // namespace
}  // namespace mpb
