#include "mpbench/server/response_cache.hpp"

#include <exception>

namespace mpb::server {

std::string ResponseCache::get(const std::string& key, const std::string& version,
                               const std::function<std::string()>& compute) {
  const std::string flight = key + '\n' + version;
  std::promise<std::string> mine;
  std::shared_future<std::string> theirs;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = entries_.find(key);
    if (it != entries_.end() && it->second.version == version) return it->second.body;
    // A miss that is already being computed: wait for that one instead of computing it again
    // (every viewer of a running experiment asks at once when a trial lands).
    if (auto f = in_flight_.find(flight); f != in_flight_.end())
      theirs = f->second;
    else
      in_flight_.emplace(flight, mine.get_future().share());
  }
  if (theirs.valid()) return theirs.get();  // rethrows the computing request's error

  std::string body;
  try {
    body = compute();
  } catch (...) {
    mine.set_exception(std::current_exception());
    std::lock_guard<std::mutex> lock(mutex_);
    in_flight_.erase(flight);
    throw;
  }
  mine.set_value(body);
  std::lock_guard<std::mutex> lock(mutex_);
  in_flight_.erase(flight);
  if (entries_.size() >= max_entries_ && !entries_.count(key)) entries_.clear();
  entries_[key] = Entry{version, body};
  return body;
}

void ResponseCache::clear() {
  std::lock_guard<std::mutex> lock(mutex_);
  entries_.clear();
}

}  // namespace mpb::server
