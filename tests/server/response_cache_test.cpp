// The response cache: a hit never recomputes, a new version does, an error is not stored, and
// requests racing for one missing key and version compute it exactly once (single flight).
#include "mpbench/server/response_cache.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

namespace mpb::server {
namespace {

TEST(ResponseCache, HitsReuseTheBodyUntilTheVersionChanges) {
  ResponseCache cache;
  int computed = 0;
  auto body = [&](std::string text) {
    return [&computed, text] {
      ++computed;
      return text;
    };
  };
  EXPECT_EQ(cache.get("summary:1", "v1", body("first")), "first");
  EXPECT_EQ(cache.get("summary:1", "v1", body("unused")), "first");
  EXPECT_EQ(computed, 1);
  EXPECT_EQ(cache.get("summary:1", "v2", body("second")), "second");
  EXPECT_EQ(cache.get("summary:2", "v2", body("other key")), "other key");
  EXPECT_EQ(computed, 3);
}

TEST(ResponseCache, AnErrorReachesTheCallerAndIsNotStored) {
  ResponseCache cache;
  EXPECT_THROW(cache.get("k", "v", []() -> std::string { throw std::runtime_error("db gone"); }),
               std::runtime_error);
  EXPECT_EQ(cache.get("k", "v", [] { return std::string("now"); }), "now");
}

TEST(ResponseCache, ConcurrentMissesOfOneVersionComputeOnce) {
  ResponseCache cache;
  std::atomic<int> computed{0}, wrong{0};
  for (const std::string version : {"v1", "v2"}) {
    std::vector<std::thread> threads;
    for (int t = 0; t < 8; ++t)
      threads.emplace_back([&] {
        for (int i = 0; i < 500; ++i) {
          const std::string got = cache.get("summary:1", version, [&] {
            ++computed;
            return "body of " + version;
          });
          if (got != "body of " + version) ++wrong;
        }
      });
    for (auto& t : threads) t.join();
  }
  EXPECT_EQ(wrong.load(), 0);
  EXPECT_EQ(computed.load(), 2);  // once per version, however the 8 x 500 requests interleave
}

}  // namespace
}  // namespace mpb::server
