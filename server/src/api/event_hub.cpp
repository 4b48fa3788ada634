#include "mpbench/server/event_hub.hpp"

namespace mpb::server {

namespace {
// A client that stopped reading keeps at most this many pending events.
constexpr size_t kMailbox = 256;
}  // namespace

std::optional<Event> EventHub::Subscription::next(std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait_for(lock, timeout, [&] { return closed_ || !queue_.empty(); });
  if (queue_.empty()) return std::nullopt;
  Event e = std::move(queue_.front());
  queue_.pop_front();
  return e;
}

bool EventHub::Subscription::closed() const {
  std::lock_guard<std::mutex> lock(const_cast<std::mutex&>(mutex_));
  return closed_;
}

std::shared_ptr<EventHub::Subscription> EventHub::subscribe() {
  auto s = std::make_shared<Subscription>();
  std::lock_guard<std::mutex> lock(mutex_);
  if (closed_) s->closed_ = true;
  subs_.insert(s);
  return s;
}

void EventHub::unsubscribe(const std::shared_ptr<Subscription>& s) {
  std::lock_guard<std::mutex> lock(mutex_);
  subs_.erase(s);
}

void EventHub::publish(const Event& e) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& s : subs_) {
    {
      std::lock_guard<std::mutex> inner(s->mutex_);
      if (s->queue_.size() >= kMailbox) s->queue_.pop_front();
      s->queue_.push_back(e);
    }
    s->cv_.notify_one();
  }
}

void EventHub::close() {
  std::lock_guard<std::mutex> lock(mutex_);
  closed_ = true;
  for (const auto& s : subs_) {
    {
      std::lock_guard<std::mutex> inner(s->mutex_);
      s->closed_ = true;
    }
    s->cv_.notify_all();
  }
}

size_t EventHub::subscribers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return subs_.size();
}

}  // namespace mpb::server
