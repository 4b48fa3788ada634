#pragma once
// Fan-out of server-sent events: the job queue publishes, every /api/events connection has
// its own bounded mailbox. A slow client loses its oldest events rather than blocking workers.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

namespace mpb::server {

struct Event {
  std::string name;  // "progress" or "experiment"
  std::string data;  // one line of JSON
};

class EventHub {
 public:
  class Subscription {
   public:
    // Next event, or nullopt after `timeout` (send a keep-alive) or when the hub is closed.
    std::optional<Event> next(std::chrono::milliseconds timeout);
    bool closed() const;

   private:
    friend class EventHub;
    std::mutex mutex_;
    std::condition_variable cv_;
    std::deque<Event> queue_;
    bool closed_ = false;
  };

  std::shared_ptr<Subscription> subscribe();
  void unsubscribe(const std::shared_ptr<Subscription>& s);
  void publish(const Event& e);
  // Wakes and ends every subscription (server shutdown).
  void close();
  size_t subscribers() const;

 private:
  mutable std::mutex mutex_;
  std::set<std::shared_ptr<Subscription>> subs_;
  bool closed_ = false;
};

}  // namespace mpb::server
