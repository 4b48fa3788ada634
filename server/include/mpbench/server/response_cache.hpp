#pragma once
// Memoised response bodies keyed by request, valid while a version fingerprint (e.g. the
// trials' count and max id) is unchanged. The fingerprint is read from the database on every
// request, so writes by other processes (an `mpbench import`) invalidate entries too.
#include <functional>
#include <map>
#include <mutex>
#include <string>

namespace mpb::server {

class ResponseCache {
 public:
  explicit ResponseCache(size_t max_entries = 512) : max_entries_(max_entries) {}
  // The cached body for key at version, or compute() stored and returned.
  std::string get(const std::string& key, const std::string& version,
                  const std::function<std::string()>& compute);
  void clear();

 private:
  struct Entry {
    std::string version, body;
  };
  size_t max_entries_;
  std::mutex mutex_;
  std::map<std::string, Entry> entries_;
};

}  // namespace mpb::server
