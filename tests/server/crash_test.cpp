// Crash test: kill -9 the server mid-run, restart it on the same database, and the experiment
// finishes with exactly the trials an uninterrupted run produces (apart from timing fields).
#include <gtest/gtest.h>

#include <map>

#include "db/temp_dir.hpp"
#include "mpbench/experiment/trial.hpp"
#include "server/server_process.hpp"

namespace mpb {
namespace {

using nlohmann::json;
using testing_support::process_ended;
using testing_support::ServerProcess;
using testing_support::TempDir;

using Identity = std::tuple<std::string, int, std::string, std::string, uint64_t>;

// Trials by identity, each without row ids and timing-dependent fields.
std::map<Identity, json> comparable(const std::vector<json>& trials, size_t* duplicates) {
  std::map<Identity, json> out;
  *duplicates = 0;
  for (json t : trials) {
    Identity key{t["map_uid"].get<std::string>(), t["problem_index"].get<int>(),
                 t["frontend"].get<std::string>(), t["backend"].get<std::string>(),
                 t["seed"].get<uint64_t>()};
    for (const char* k : {"id", "experiment_id", "map_id"}) t.erase(k);
    for (const auto& k : timing_fields()) t.erase(k);
    if (!out.emplace(key, std::move(t)).second) ++*duplicates;
  }
  return out;
}

TEST(Crash, KillNineMidRunThenRestartFinishesWithTheUninterruptedTrialSet) {
  TempDir dir;
  std::vector<std::string> backends;
  json spec;
  std::map<Identity, json> reference;
  {
    ServerProcess server(dir.file("reference.db"));
    auto c = server.client();
    const json planners = testing_support::body_json(c.Get("/api/planners"));
    for (const auto& b : planners["backends"])
      if (backends.size() < 2) backends.push_back(b["name"]);
    const int maps = static_cast<int>((60 + 3 * backends.size() - 1) / (3 * backends.size()));
    spec = testing_support::small_spec("crash", maps, 3, backends);
    auto r = c.Post("/api/experiments", spec.dump(), "application/json");
    ASSERT_TRUE(r);
    ASSERT_EQ(r->status, 202) << r->body;
    const int64_t id = json::parse(r->body)["id"];
    ASSERT_EQ(testing_support::wait_final(c, id, 300)["status"], "done");
    size_t dups = 0;
    reference = comparable(testing_support::all_trials(c, id), &dups);
    EXPECT_EQ(dups, 0u);
  }
  ASSERT_GE(reference.size(), 60u);

  const std::string db = dir.file("crash.db");
  int64_t id = 0;
  int64_t done_at_kill = 0;
  {
    ServerProcess server(db, {}, 1);
    auto c = server.client();
    auto r = c.Post("/api/experiments", spec.dump(), "application/json");
    ASSERT_TRUE(r);
    id = json::parse(r->body)["id"];
    // Wait until some, not all, trials are in, then kill without any chance to clean up.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (std::chrono::steady_clock::now() < deadline) {
      auto e =
          testing_support::body_json(c.Get(("/api/experiments/" + std::to_string(id)).c_str()));
      done_at_kill = e["progress"]["done"];
      if (done_at_kill >= 10) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    server.stop(SIGKILL);
  }
  EXPECT_GE(done_at_kill, 10);
  EXPECT_LT(done_at_kill, static_cast<int64_t>(reference.size()));
  {
    ServerProcess server(db);
    auto c = server.client();
    const auto e = testing_support::wait_final(c, id, 300);
    ASSERT_EQ(e["status"], "done") << e.dump();
    EXPECT_EQ(e["progress"]["done"], reference.size());
    const auto trials = testing_support::all_trials(c, id);
    EXPECT_EQ(trials.size(), reference.size());  // nothing lost, nothing twice
    size_t dups = 0;
    const auto resumed = comparable(trials, &dups);
    EXPECT_EQ(dups, 0u);
    ASSERT_EQ(resumed.size(), reference.size());
    for (const auto& [key, line] : reference) {
      auto it = resumed.find(key);
      ASSERT_NE(it, resumed.end()) << std::get<0>(key);
      EXPECT_EQ(it->second, line) << std::get<0>(key) << " problem " << std::get<1>(key);
    }
  }
}

// A test process that dies without running its destructors, as one does when a sanitizer report
// aborts it, takes its server with it: an orphaned server would hold ctest's output pipe open
// and make ctest wait for its timeout before it reports the failure.
TEST(Crash, ATestProcessThatDiesWithoutCleanupTakesItsServerWithIt) {
  TempDir dir;
  int report[2];
  ASSERT_EQ(pipe(report), 0);
  const pid_t test = fork();
  ASSERT_GE(test, 0);
  if (test == 0) {
    close(report[0]);
    pid_t server = -1;
    try {
      server = (new ServerProcess(dir.file("orphan.db")))->pid();  // never deleted: no cleanup
    } catch (...) {
    }
    const ssize_t n = write(report[1], &server, sizeof server);
    _exit(n == sizeof server ? 0 : 1);
  }
  close(report[1]);
  pid_t server = -1;
  const ssize_t n = read(report[0], &server, sizeof server);
  close(report[0]);
  int status = 0;
  ASSERT_EQ(waitpid(test, &status, 0), test);
  ASSERT_EQ(n, static_cast<ssize_t>(sizeof server));
  ASSERT_GT(server, 0) << "the test process could not start its server";
  const bool ended = process_ended(server, 120, /*zombie_ended=*/true);
  if (!ended) kill(server, SIGKILL);
  EXPECT_TRUE(ended) << "the server outlived its test process";
}

}  // namespace
}  // namespace mpb
