// Requests that used to crash, stall or exhaust the server (issue 14), each against a real
// `mpbench serve` over real sockets: refused with a 4xx before anything big is allocated, the
// server still answering /api/health, its RSS below 300 MB.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "db/temp_dir.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::RawSocket;
using testing_support::ServerProcess;
using testing_support::TempDir;

constexpr double kMaxRssMb = 300;

int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0) return -1;
  return std::atoi(response.c_str() + 9);
}

std::string body_of(const std::string& response) {
  const auto at = response.find("\r\n\r\n");
  return at == std::string::npos ? "" : response.substr(at + 4);
}

void expect_healthy(ServerProcess& server, const std::string& when) {
  auto c = server.client();
  auto h = c.Get("/api/health");
  ASSERT_TRUE(h) << when << ": no answer to /api/health";
  EXPECT_EQ(h->status, 200) << when;
  EXPECT_LT(server.rss_mb(), kMaxRssMb) << when;
}

// The largest file the dashboard serves (Plotly's bundle once npm packages are installed).
std::string largest_static_file() {
  const std::string plotly = "/node_modules/plotly.js-dist-min/plotly.min.js";
  return std::filesystem::exists(std::string(MPBENCH_SOURCE_DIR) + "/web" + plotly) ? plotly
                                                                                    : "/index.html";
}

// `head -c N /dev/zero | gzip`: a small body that inflates to N bytes.
std::string gzip_of_zeros(size_t n) {
  const std::string cmd = "head -c " + std::to_string(n) + " /dev/zero | gzip -1 -c";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(cmd.c_str(), "r"), ::pclose);
  std::string out;
  char buf[65536];
  size_t got = 0;
  while (pipe && (got = std::fread(buf, 1, sizeof buf, pipe.get())) > 0) out.append(buf, got);
  return out;
}

std::string post_head(const std::string& path, const std::string& extra_headers) {
  return "POST " + path + " HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\n" +
         extra_headers + "\r\n";
}

TEST(Hardening, MultiRangeRequestsAreRefusedWithoutAToken) {
  TempDir dir;
  const std::string tokens = dir.file("tokens");
  std::ofstream(tokens) << "s3cret\n";
  ServerProcess server(dir.file("r.db"), {"--token-file", tokens, "--private"});
  auto c = server.client();
  std::string ranges = "bytes=0-";
  for (int i = 1; i < 2000; ++i) ranges += ",0-";
  const std::string file = largest_static_file();
  for (const std::string& path : {file, std::string("/api/health")}) {
    auto r = c.Get(path.c_str(), {{"Range", ranges}});
    ASSERT_TRUE(r) << path;
    EXPECT_EQ(r->status, 416) << path;
    EXPECT_EQ(json::parse(r->body)["error"]["code"], "range_not_satisfiable") << r->body;
    EXPECT_LT(r->body.size(), 1000u);
    expect_healthy(server, "after 2,000 ranges on " + path);
  }
  // One range still works on files; API answers ignore Range and come whole.
  auto one = c.Get(file.c_str(), {{"Range", "bytes=10-109"}});
  ASSERT_TRUE(one);
  EXPECT_EQ(one->status, 206);
  EXPECT_EQ(one->body.size(), 100u);
  auto api = c.Get("/api/health", {{"Range", "bytes=0-3"}});
  ASSERT_TRUE(api);
  EXPECT_EQ(api->status, 200);
  EXPECT_EQ(json::parse(api->body)["status"], "ok");
}

TEST(Hardening, BodyCapHoldsForChunkedGzipAndHugeLengths) {
  TempDir dir;
  ServerProcess server(dir.file("b.db"), {"--max-body-mb", "1"});
  const int port = server.port();
  {  // 8 MB in 64 KB chunks: refused once 1 MB has been decoded.
    RawSocket s(port);
    ASSERT_TRUE(s.send(post_head("/api/experiments", "Transfer-Encoding: chunked\r\n")));
    const std::string chunk(65536, ' ');
    for (int i = 0; i < 128; ++i)
      if (!s.send("10000\r\n" + chunk + "\r\n")) break;  // the server may close early
    (void)s.send("0\r\n\r\n");
    const std::string r = s.read_all();
    EXPECT_EQ(status_of(r), 413) << r.substr(0, 300);
    EXPECT_NE(body_of(r).find("after decoding"), std::string::npos) << r.substr(0, 300);
  }
  expect_healthy(server, "after a chunked 8 MB body");
  {  // ~200 KB of gzip that inflates to 200 MB.
    const std::string bomb = gzip_of_zeros(200u << 20);
    ASSERT_GT(bomb.size(), 1000u);
    ASSERT_LT(bomb.size(), 1u << 20);  // under the raw cap: only decoding can exceed it
    RawSocket s(port);
    ASSERT_TRUE(s.send(post_head("/api/experiments", "Content-Encoding: gzip\r\nContent-Length: " +
                                                         std::to_string(bomb.size()) + "\r\n")));
    (void)s.send(bomb);
    const std::string r = s.read_all();
    EXPECT_EQ(status_of(r), 413) << r.substr(0, 300);
  }
  expect_healthy(server, "after a gzip bomb");
  {  // A claimed 10 GB: refused from the head alone, nothing read.
    RawSocket s(port);
    ASSERT_TRUE(s.send(post_head("/api/maps/upload", "Content-Length: 10737418240\r\n")));
    const std::string r = s.read_all();
    EXPECT_EQ(status_of(r), 413) << r.substr(0, 300);
  }
  {  // A transfer coding the server cannot bound.
    RawSocket s(port);
    ASSERT_TRUE(s.send(post_head("/api/experiments", "Transfer-Encoding: gzip, chunked\r\n")));
    const std::string r = s.read_all();
    EXPECT_EQ(status_of(r), 400) << r.substr(0, 300);
  }
  // A small gzip body is decoded and taken as before.
  const json spec = testing_support::small_spec("gz", 1, 1);
  const std::string cmd = "printf '%s' '" + spec.dump() + "' | gzip -c";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(cmd.c_str(), "r"), ::pclose);
  std::string gz;
  char buf[4096];
  size_t got = 0;
  while ((got = std::fread(buf, 1, sizeof buf, pipe.get())) > 0) gz.append(buf, got);
  RawSocket s(port);
  ASSERT_TRUE(s.send(post_head("/api/experiments",
                               "Connection: close\r\nContent-Encoding: "
                               "gzip\r\nContent-Length: " +
                                   std::to_string(gz.size()) + "\r\n") +
                     gz));
  const std::string r = s.read_all();
  EXPECT_EQ(status_of(r), 202) << r.substr(0, 300);
}

TEST(Hardening, ABodyRefusedUnreadIsNotTakenForTheNextRequest) {
  TempDir dir;
  const std::string tokens = dir.file("tokens");
  std::ofstream(tokens) << "s3cret\n";
  ServerProcess server(dir.file("n.db"), {"--token-file", tokens});
  RawSocket s(server.port());
  const std::string body = "{\"name\":\"x\"}\r\n\r\nGET /api/nothing HTTP/1.1\r\n\r\n";
  // No token: 401 before the body is read; then the same connection asks for /api/health.
  ASSERT_TRUE(s.send(
      post_head("/api/experiments", "Content-Length: " + std::to_string(body.size()) + "\r\n") +
      body + "GET /api/health HTTP/1.1\r\nHost: x\r\n\r\n"));
  const std::string r = s.read_all();
  EXPECT_EQ(status_of(r), 401) << r;
  EXPECT_NE(r.find("Connection: close"), std::string::npos) << r;
  EXPECT_EQ(r.find("HTTP/1.1 404"), std::string::npos) << "the body was read as a request: " << r;
  EXPECT_EQ(r.find("HTTP/1.1 400"), std::string::npos) << r;
  expect_healthy(server, "after a refused body");
}

TEST(Hardening, FailedUploadsLeaveNoTemporaryFile) {
  TempDir dir;
  const std::string tmp = dir.file("tmp");
  std::filesystem::create_directories(tmp);
  ServerProcess server(dir.file("u.db"), {}, 1, {"TMPDIR=" + tmp});
  auto c = server.client();
  const std::string huge_claim =
      "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
      "WIDTH 100000000\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100000000\nDATA binary\n"
      "0123456789";
  for (const std::string& body : {std::string("not a point cloud"), huge_claim,
                                  std::string("# .PCD v0.7\nFIELDS x y z\nDATA ascii\n1 2\n")}) {
    auto r = c.Post("/api/maps/upload?format=pcd", body, "application/octet-stream");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status / 100, 4) << r->body;
    expect_healthy(server, "after a failed upload");
  }
  size_t left = 0;
  for ([[maybe_unused]] const auto& f : std::filesystem::directory_iterator(tmp)) ++left;
  EXPECT_EQ(left, 0u);
}

TEST(Hardening, SlowAndIdleClientsDoNotStallHealth) {
  TempDir dir;
  // Four request threads: every held connection below would have taken one before.
  ServerProcess server(dir.file("s.db"), {"--http-threads", "4"});
  std::vector<std::unique_ptr<RawSocket>> held;
  for (int i = 0; i < 50; ++i) {  // a request line and one header, then nothing
    held.push_back(std::make_unique<RawSocket>(server.port()));
    ASSERT_TRUE(held.back()->send("GET /api/health HTTP/1.1\r\nHost: x\r\n"));
  }
  for (int i = 0; i < 50; ++i)  // connected, silent
    held.push_back(std::make_unique<RawSocket>(server.port()));
  auto c = server.client();
  for (int i = 0; i < 30; ++i) {
    auto h = c.Get("/api/health");
    ASSERT_TRUE(h) << "probe " << i << " with 100 slow connections open";
    EXPECT_EQ(h->status, 200);
  }
  EXPECT_LT(server.rss_mb(), kMaxRssMb);
}

TEST(Hardening, HealthAnswersWhileEveryRequestThreadIsBusy) {
  TempDir dir;
  ServerProcess server(dir.file("busy.db"), {"--http-threads", "2", "--body-timeout-s", "3600"});
  std::vector<std::unique_ptr<RawSocket>> uploads;
  for (int i = 0; i < 2; ++i) {  // bodies that never finish: both request threads wait in reads
    uploads.push_back(std::make_unique<RawSocket>(server.port()));
    ASSERT_TRUE(uploads.back()->send(
        post_head("/api/maps/upload?format=xyz", "Content-Length: 100000\r\n") + "0 0 0\n"));
  }
  auto c = server.client();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  json h;
  while (std::chrono::steady_clock::now() < deadline) {
    h = testing_support::body_json(c.Get("/api/health"));
    if (h["requests"] == 2) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_EQ(h["requests"], 2) << h.dump();
  for (int i = 0; i < 30; ++i) {
    auto r = c.Get("/api/health");
    ASSERT_TRUE(r) << "probe " << i << " with every request thread busy";
    EXPECT_EQ(r->status, 200);
  }
}

TEST(Hardening, AHeadThatNeverCompletesGets408AndIsClosed) {
  TempDir dir;
  ServerProcess server(dir.file("h.db"), {"--head-timeout-s", "1"});
  RawSocket s(server.port());
  ASSERT_TRUE(s.send("GET /api/health HTTP/1.1\r\nHost: x\r\n"));  // no blank line, ever
  const std::string r = s.read_all();                              // until the server closes
  EXPECT_EQ(status_of(r), 408) << r;
  EXPECT_EQ(json::parse(body_of(r))["error"]["code"], "request_timeout");
}

TEST(Hardening, OversizedHeadsGet431) {
  TempDir dir;
  ServerProcess server(dir.file("o.db"));
  RawSocket s(server.port());
  std::string head = "GET /api/health HTTP/1.1\r\nHost: x\r\n";
  while (head.size() < (80u << 10)) head += "X-Filler: " + std::string(1000, 'a') + "\r\n";
  (void)s.send(head);
  const std::string r = s.read_all();
  EXPECT_EQ(status_of(r), 431) << r.substr(0, 200);
  expect_healthy(server, "after an 80 KB head");
}

TEST(Hardening, EventStreamsHoldNoRequestThreadAndAreCapped) {
  TempDir dir;
  ServerProcess server(dir.file("e.db"), {"--http-threads", "2", "--max-event-streams", "40"});
  std::vector<std::unique_ptr<RawSocket>> streams;
  for (int i = 0; i < 40; ++i) {
    streams.push_back(std::make_unique<RawSocket>(server.port()));
    ASSERT_TRUE(streams.back()->send("GET /api/events HTTP/1.1\r\nHost: x\r\n\r\n"));
    const std::string hello = streams.back()->read_until(": connected");
    ASSERT_NE(hello.find(": connected"), std::string::npos) << "stream " << i << ": " << hello;
    EXPECT_NE(hello.find("text/event-stream"), std::string::npos);
  }
  // Two request threads, forty streams open: requests are still served.
  expect_healthy(server, "with 40 event streams open");
  auto c = server.client();
  EXPECT_EQ(testing_support::body_json(c.Get("/api/health"))["event_streams"], 40);
  auto over = c.Get("/api/events");
  ASSERT_TRUE(over);
  EXPECT_EQ(over->status, 503);
  EXPECT_EQ(json::parse(over->body)["error"]["code"], "unavailable");
  // Every stream hears about a new experiment.
  auto r = c.Post("/api/experiments", testing_support::small_spec("ev", 1, 1).dump(),
                  "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202);
  for (auto& s : streams) {
    const std::string got = s->read_until("event: experiment");
    EXPECT_NE(got.find("event: experiment"), std::string::npos);
  }
  // A closed stream frees its place.
  streams.pop_back();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  int open = 40;
  while (open == 40 && std::chrono::steady_clock::now() < deadline) {
    open = testing_support::body_json(c.Get("/api/health"))["event_streams"];
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_EQ(open, 39);
}

TEST(Hardening, ManyKeptAliveConnectionsBeyondTheThreadCount) {
  TempDir dir;
  ServerProcess server(dir.file("k.db"), {"--http-threads", "2"});
  std::vector<std::unique_ptr<httplib::Client>> clients;
  for (int i = 0; i < 200; ++i) {  // each keeps its connection open after one request
    clients.push_back(std::make_unique<httplib::Client>("127.0.0.1", server.port()));
    clients.back()->set_keep_alive(true);
    clients.back()->set_read_timeout(60, 0);
    auto r = clients.back()->Get("/api/health");
    ASSERT_TRUE(r) << "client " << i;
    EXPECT_EQ(r->status, 200);
  }
  EXPECT_GE(testing_support::body_json(server.client().Get("/api/health"))["connections"], 200);
  for (auto& cl : clients) {  // and each is served again on the same connection
    auto r = cl->Get("/api/health");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
  }
}

TEST(Hardening, HealthShowsNoFilePathsAndCsvCellsAreNotFormulas) {
  TempDir dir;
  const std::string db = dir.file("secret-location.db");
  ServerProcess server(db);
  auto c = server.client();
  auto h = c.Get("/api/health");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->body.find("secret-location"), std::string::npos) << h->body;
  auto r = c.Post("/api/experiments",
                  testing_support::small_spec("=HYPERLINK(\"http://x\",\"y\")", 1, 1).dump(),
                  "application/json");
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 202) << r->body;
  const int64_t id = json::parse(r->body)["id"];
  ASSERT_EQ(testing_support::wait_final(c, id)["status"], "done");
  auto csv = c.Get(("/api/experiments/" + std::to_string(id) + "/results.csv").c_str());
  ASSERT_TRUE(csv);
  EXPECT_NE(csv->body.find("\"'=HYPERLINK("), std::string::npos) << csv->body.substr(0, 500);
  EXPECT_EQ(csv->body.find(",=HYPERLINK"), std::string::npos);
  EXPECT_EQ(csv->body.find(",\"=HYPERLINK"), std::string::npos);
}

TEST(Hardening, ExperimentSizesAreCountedIn64Bits) {
  TempDir dir;
  ServerProcess server(dir.file("c.db"));
  auto c = server.client();
  for (const int sets : {21475, 42950}) {  // 2.1e9 and 4.3e9 maps: past 2^31 both
    json spec = testing_support::small_spec("wrap", 1, 1);
    spec["maps"] = json::array();
    for (int i = 0; i < sets; ++i) spec["maps"].push_back({{"kind", "maze"}, {"count", 100000}});
    auto r = c.Post("/api/experiments", spec.dump(), "application/json");
    ASSERT_TRUE(r) << sets;
    EXPECT_EQ(r->status, 422) << sets << ": " << r->body.substr(0, 300);
    expect_healthy(server, std::to_string(sets) + " map sets");
  }
  EXPECT_EQ(testing_support::body_json(c.Get("/api/experiments"))["experiments"].size(), 0u);
}

TEST(Hardening, SigtermEndsAServerWhoseHandlerIsStuck) {
  TempDir dir;
  ServerProcess server(dir.file("g.db"), {"--stop-grace-s", "1"});
  // Issue 14 item 7: this PLY header made the upload handler loop forever. Whether it still
  // does (the parser's fix is another engineer's) or is refused, SIGTERM must end the server.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement face 1000000000000000000\nelement vertex 1\n"
      "property float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n";
  RawSocket upload(server.port());
  ASSERT_TRUE(upload.send(post_head("/api/maps/upload?format=ply",
                                    "Content-Length: " + std::to_string(ply.size()) + "\r\n") +
                          ply));
  // Until the upload is either answered or being handled (health is answered by the poller,
  // so it does not count itself).
  auto c = server.client();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline) {
    if (testing_support::body_json(c.Get("/api/health"))["requests"] >= 1) break;
    pollfd p{upload.fd(), POLLIN, 0};
    if (::poll(&p, 1, 20) > 0) break;
  }
  ::kill(server.pid(), SIGTERM);
  const int status = server.wait_exit(120);
  EXPECT_TRUE(status == 0 || status == 1) << "exit status " << status;
}

}  // namespace
}  // namespace mpb
