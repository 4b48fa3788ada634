// Issue 14's admission items against a real `mpbench serve` over real sockets: each hostile spec
// or upload is refused with a 422 naming the limit before anything is allocated, a hostile stored
// map fails its trials instead of the worker, the server stays up, and its peak RSS stays small.
#include <sys/resource.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "db/temp_dir.hpp"
#include "mpbench/map/mpmap_io.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::ServerProcess;
using testing_support::TempDir;

void expect_refused(const httplib::Result& r, const std::string& limit, const std::string& what) {
  ASSERT_TRUE(r) << what << ": no answer (server down?)";
  EXPECT_EQ(r->status, 422) << what << ": " << r->body;
  const auto body = json::parse(r->body, nullptr, false);
  ASSERT_TRUE(body.is_object()) << what << ": " << r->body;
  const std::string message = body["error"]["message"];
  EXPECT_NE(message.find(limit), std::string::npos) << what << ": " << message;
}

TEST(Admission, HostileSpecsAndUploadsAreRefusedNamingTheLimit) {
  TempDir dir;
  ServerProcess server(dir.file("admission.db"), {}, 1);
  auto c = server.client();
  auto post = [&](const std::string& path, const std::string& body,
                  const char* type = "application/json") {
    return c.Post(path.c_str(), body, type);
  };
  json spec = testing_support::small_spec("admission", 1, 1);

  // Item 2: the poison pill (radius 9.5e-6 m wraps the ECS grid's 2^64 cells to 0).
  json pill = spec;
  pill["maps"][0]["params"] = {{"size_x", 20}, {"size_y", 20}, {"size_z", 40}};
  pill["robot"] = {{"radius", 9.5367431640625e-06}};
  expect_refused(post("/api/experiments", pill.dump()), "ECS grid", "item 2");
  // Item 11: no cell cap on specs (2.5e11 cells; a 0.01 m radius).
  json cells = spec;
  cells["maps"][0]["params"] = {{"size_x", 200}, {"size_y", 200}, {"size_z", 50}};
  cells["resolution"] = 0.02;
  expect_refused(post("/api/experiments", cells.dump()), "max_grid_cells", "item 11 resolution");
  cells["resolution"] = 1.0;
  cells["robot"] = {{"radius", 0.01}};
  expect_refused(post("/api/experiments", cells.dump()), "max_grid_cells", "item 11 radius");
  // Item 15: 42,950 sets of 100,000 maps wrapped a 32-bit count.
  json sets = spec;
  sets["maps"] = json::array();
  for (int i = 0; i < 42950; ++i) sets["maps"].push_back({{"kind", "maze"}, {"count", 100000}});
  expect_refused(post("/api/experiments", sets.dump()), "max_maps", "item 15");

  // Item 12: a 17-byte upload whose 0.2 m ECS grid is 751^3 cells.
  expect_refused(
      post("/api/maps/upload?format=xyz&resolution=1", "0 0 0\n150 150 150\n", "text/plain"),
      "ECS grid", "item 12");
  // Item 4: two points 419 km apart.
  expect_refused(
      post("/api/maps/upload?format=xyz", "0 0 0\n209715.2 209715.2 419430.4\n", "text/plain"),
      "max_grid_cells", "item 4");
  // Item 13: a 150-byte PCD claiming 1e8 points.
  expect_refused(post("/api/maps/upload?format=pcd",
                      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                      "WIDTH 100000000\nHEIGHT 1\nPOINTS 100000000\nDATA ascii\n1 2 3\n",
                      "application/octet-stream"),
                 "max_cloud_points", "item 13");
  // Item 7: a PLY element of 1e18 entries before the vertices.
  const auto ply = post("/api/maps/upload?format=ply",
                        "ply\nformat ascii 1.0\nelement face 1000000000000000000\n"
                        "property list uchar int vertex_indices\nelement vertex 1\n"
                        "property float x\nproperty float y\nproperty float z\nend_header\n1 2 3\n",
                        "application/octet-stream");
  ASSERT_TRUE(ply);
  EXPECT_EQ(ply->status, 422) << ply->body;
  EXPECT_NE(ply->body.find("claims"), std::string::npos) << ply->body;
  // A generated map whose planning grid is too large, and a seed above 2^53 - 1.
  expect_refused(post("/api/maps", R"({"kind":"maze","resolution":0.02,)"
                                   R"("params":{"size_x":200,"size_y":200,"size_z":50}})"),
                 "max_grid_cells", "generated map");
  const auto seed = post("/api/maps", R"({"kind":"maze","seed":9007199254740992})");
  ASSERT_TRUE(seed);
  EXPECT_EQ(seed->status, 422) << seed->body;
  // Item 19: query integers follow the same strict grammar (no spaces, no hex).
  for (const char* bad : {"/api/maps?limit=%205", "/api/maps?limit=5%20", "/api/maps?limit=0x10"}) {
    const auto r = c.Get(bad);
    ASSERT_TRUE(r) << bad;
    EXPECT_EQ(r->status, 400) << bad << ": " << r->body;
  }
  const auto fine = c.Get("/api/maps?limit=5");
  ASSERT_TRUE(fine);
  EXPECT_EQ(fine->status, 200) << fine->body;

  // Item 3: a CRC-valid 1 x 1 x 2 .mpmap at 419430.4 m named by a "file" spec: accepted (the
  // server does not read files at submission), then its trials fail at the map stage and the
  // worker lives on to run the next experiment.
  const std::string relative =
      "admission_test_" + std::to_string(::getpid()) + "_huge.mpmap";  // relative to the server
  VoxelMap huge(Eigen::Vector3d::Zero(), 419430.4, Eigen::Vector3i(1, 1, 2));
  huge.set_occupied(Eigen::Vector3i(0, 0, 0));
  ASSERT_TRUE(save_mpmap(huge, relative).ok());
  json file = spec;
  file["maps"] = json::array({{{"kind", "file"}, {"files", {relative}}}});
  const auto accepted = post("/api/experiments", file.dump());
  ASSERT_TRUE(accepted);
  ASSERT_EQ(accepted->status, 202) << accepted->body;
  const int64_t id = json::parse(accepted->body)["id"];
  const json final_state = testing_support::wait_final(c, id, 300);
  std::filesystem::remove(relative);
  EXPECT_TRUE(final_state["status"] == "done" || final_state["status"] == "failed")
      << final_state.dump();
  const auto next = post("/api/experiments", spec.dump());
  ASSERT_TRUE(next);
  ASSERT_EQ(next->status, 202) << next->body;
  EXPECT_EQ(testing_support::wait_final(c, json::parse(next->body)["id"], 300)["status"], "done");

  const auto health = c.Get("/api/health");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  ASSERT_TRUE(server.alive());
  server.stop();
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);  // the server, now waited for
  EXPECT_LT(children.ru_maxrss / 1024.0, 300.0)
      << "server peak RSS " << children.ru_maxrss << " KiB";
}

// The task worker processes parse specs and admit stored maps under the server's limits, not
// the engine's defaults: a 20 x 20 x 20 .mpmap named by a "file" spec fails its trials at the map
// stage, naming the limit, under `serve --max-grid-cells 1000` (under the defaults it would fly).
TEST(Admission, TaskWorkersAdmitStoredMapsUnderTheServersLimits) {
  TempDir dir;
  ServerProcess server(dir.file("limits.db"), {"--max-grid-cells", "1000"}, 1);
  auto c = server.client();
  const std::string relative = "admission_test_" + std::to_string(::getpid()) + "_8000.mpmap";
  VoxelMap cube(Eigen::Vector3d::Zero(), 0.1, Eigen::Vector3i(20, 20, 20));
  cube.set_occupied(Eigen::Vector3i(10, 10, 10));
  ASSERT_TRUE(save_mpmap(cube, relative).ok());
  json spec = testing_support::small_spec("worker_limits", 1, 1);
  spec["maps"] = json::array({{{"kind", "file"}, {"files", {relative}}}});
  const auto accepted = c.Post("/api/experiments", spec.dump(), "application/json");
  ASSERT_TRUE(accepted);
  ASSERT_EQ(accepted->status, 202) << accepted->body;
  const int64_t id = json::parse(accepted->body)["id"];
  testing_support::wait_final(c, id, 300);
  std::filesystem::remove(relative);
  const auto trials = testing_support::all_trials(c, id);
  ASSERT_FALSE(trials.empty());
  for (const auto& t : trials) {
    EXPECT_EQ(t["failure_stage"], "map") << t.dump();
    EXPECT_NE(t["failure_reason"].get<std::string>().find("max_grid_cells = 1000"),
              std::string::npos)
        << t.dump();
  }
  ASSERT_TRUE(server.alive());
}

}  // namespace
}  // namespace mpb
