#pragma once
// Memoised response bodies keyed by request, valid while a version fingerprint (one
// experiment's largest trial id, say) is unchanged. The fingerprint is read from the database
// on every request, so writes by other processes (an `mpbench import`) invalidate entries too.
// Misses are computed once: concurrent requests for the same key and version wait for the first
// one's answer (single flight) rather than all recomputing it. Hits take a shared lock and copy
// the body after releasing it, so readers of a warm cache never wait for each other.
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <shared_mutex>
#include <string>

namespace mpb::server {

class ResponseCache {
 public:
  explicit ResponseCache(size_t max_entries = 512) : max_entries_(max_entries) {}
  // The cached body for key at version, or compute() stored and returned. An exception of
  // compute() reaches every request that waited for it; nothing is stored then.
  std::string get(const std::string& key, const std::string& version,
                  const std::function<std::string()>& compute);
  // The cached body for key at version, or null; never computes.
  std::shared_ptr<const std::string> peek(const std::string& key, const std::string& version) {
    return find(key, version);
  }
  void clear();

 private:
  std::shared_ptr<const std::string> find(const std::string& key, const std::string& version);
  struct Entry {
    std::string version;
    std::shared_ptr<const std::string> body;
  };
  size_t max_entries_;
  std::shared_mutex entries_mutex_;
  std::map<std::string, Entry> entries_;
  std::mutex flight_mutex_;
  std::map<std::string, std::shared_future<std::string>> in_flight_;  // key + version
};

}  // namespace mpb::server
