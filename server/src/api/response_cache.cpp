#include "mpbench/server/response_cache.hpp"

namespace mpb::server {

std::string ResponseCache::get(const std::string& key, const std::string& version,
                               const std::function<std::string()>& compute) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(key);
    if (it != entries_.end() && it->second.version == version) return it->second.body;
  }
  // Computed outside the lock: two requests may compute the same entry once each, which is
  // cheaper than serialising every summary behind one slow one.
  std::string body = compute();
  std::lock_guard<std::mutex> lock(mutex_);
  if (entries_.size() >= max_entries_ && !entries_.count(key)) entries_.clear();
  entries_[key] = Entry{version, body};
  return body;
}

void ResponseCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
}

}  // namespace mpb::server
