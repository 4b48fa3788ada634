#include "mpbench/server/response_cache.hpp"

#include <exception>

namespace mpb::server {

std::shared_ptr<const std::string> ResponseCache::find(const std::string& key,
                                                       const std::string& version) {
  std::shared_lock<std::shared_mutex> lock(entries_mutex_);
  auto it = entries_.find(key);
  if (it == entries_.end() || it->second.version != version) return nullptr;
  return it->second.body;
}

std::string ResponseCache::get(const std::string& key, const std::string& version,
                               const std::function<std::string()>& compute) {
  if (auto hit = find(key, version)) return *hit;

  const std::string flight = key + '\n' + version;
  std::promise<std::string> mine;
  std::shared_future<std::string> theirs;
  {
    std::lock_guard<std::mutex> lock(flight_mutex_);
    // Stored meanwhile: the computing request stores its body before it leaves in_flight_.
    if (auto hit = find(key, version)) return *hit;
    // A miss that is already being computed: wait for that one instead of computing it again
    // (every viewer of a running experiment asks at once when a trial lands).
    if (auto f = in_flight_.find(flight); f != in_flight_.end())
      theirs = f->second;
    else
      in_flight_.emplace(flight, mine.get_future().share());
  }
  if (theirs.valid()) return theirs.get();  // rethrows the computing request's error

  auto body = std::make_shared<std::string>();
  try {
    *body = compute();
  } catch (...) {
    mine.set_exception(std::current_exception());
    std::lock_guard<std::mutex> lock(flight_mutex_);
    in_flight_.erase(flight);
    throw;
  }
  {
    std::unique_lock<std::shared_mutex> lock(entries_mutex_);
    if (entries_.size() >= max_entries_ && !entries_.count(key)) entries_.clear();
    entries_[key] = Entry{version, body};
  }
  mine.set_value(*body);
  std::lock_guard<std::mutex> lock(flight_mutex_);
  in_flight_.erase(flight);
  return *body;
}

void ResponseCache::clear() {
  std::unique_lock<std::shared_mutex> lock(entries_mutex_);
  entries_.clear();
}

}  // namespace mpb::server
