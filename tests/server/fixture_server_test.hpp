#pragma once
// A test suite that reads one real server started on a `mpbench fixture` database: the database
// is made and the server started once per suite (both are slow), and every trial is fetched once
// so tests can recompute the server's answers from them. Config names the database file and the
// fixture's arguments: struct C { static constexpr const char* db = "x.db", *args = "--maps 9"; }.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "db/temp_dir.hpp"
#include "server/server_process.hpp"

namespace mpb::testing_support {

template <typename Config>
class FixtureServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir();
    const std::string db = dir_->file(Config::db);
    const std::string cmd =
        std::string(MPBENCH_BINARY) + " fixture --db " + db + " " + Config::args + " > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    server_ = new ServerProcess(db, {}, 1);
    auto c = server_->client();
    trials_ = all_trials(c, 1);
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
  }
  static nlohmann::json get(const std::string& path) {
    auto c = server_->client();
    auto r = c.Get(path.c_str());
    if (!r || r->status != 200) ADD_FAILURE() << path << ": " << (r ? r->body : "no response");
    return body_json(r);
  }
  static int status(const std::string& path) {
    auto c = server_->client();
    auto r = c.Get(path.c_str());
    return r ? r->status : -1;
  }
  static inline TempDir* dir_ = nullptr;
  static inline ServerProcess* server_ = nullptr;
  static inline std::vector<nlohmann::json> trials_;
};

}  // namespace mpb::testing_support
