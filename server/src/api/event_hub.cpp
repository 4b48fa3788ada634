#include "mpbench/server/event_hub.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <vector>

namespace mpb::server {

namespace {

using Clock = std::chrono::steady_clock;

const std::string kHello = "retry: 2000\n: connected\n\n";
const std::string kPing = ": ping\n\n";

}  // namespace

struct EventHub::Stream {
  int fd = -1;
  std::string out;  // chunks not yet written
  bool dead = false;
};

std::string http_chunk(const std::string& text) {
  char size[20];
  std::snprintf(size, sizeof size, "%zx\r\n", text.size());
  return size + text + "\r\n";
}

EventHub::EventHub(EventHubOptions options) : options_(options) {
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  writer_ = std::thread([this] { run(); });
}

EventHub::~EventHub() {
  close();
  if (writer_.joinable()) writer_.join();
  for (auto& [fd, s] : streams_) ::close(fd);
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void EventHub::wake() {
  const uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
}

void EventHub::queue_locked(Stream& s, const std::string& chunk) {
  if (s.dead) return;
  if (s.out.size() + chunk.size() > options_.max_pending_bytes) {
    s.dead = true;  // stopped reading: the writer closes it
    return;
  }
  s.out += chunk;
}

bool EventHub::adopt(int fd) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (closed_ || streams_.size() >= options_.max_streams) return false;
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK);
    auto s = std::make_unique<Stream>();
    s->fd = fd;
    s->out = http_chunk(kHello);
    streams_[fd] = std::move(s);
  }
  wake();
  return true;
}

void EventHub::publish(const Event& e) {
  const std::string chunk = http_chunk("event: " + e.name + "\ndata: " + e.data + "\n\n");
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [fd, s] : streams_) queue_locked(*s, chunk);
  }
  wake();
}

void EventHub::close() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closed_ = true;
  }
  wake();
}

size_t EventHub::streams() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return streams_.size();
}

bool EventHub::full() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closed_ || streams_.size() >= options_.max_streams;
}

void EventHub::run() {
  auto next_ping = Clock::now() + std::chrono::milliseconds(options_.ping_interval_ms);
  std::vector<pollfd> fds;
  for (;;) {
    fds.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (closed_) {
        // The end of each chunked body, best effort, then the sockets close.
        for (auto& [fd, s] : streams_) {
          (void)::send(fd, "0\r\n\r\n", 5, MSG_NOSIGNAL | MSG_DONTWAIT);
          ::shutdown(fd, SHUT_RDWR);
          ::close(fd);
        }
        streams_.clear();
        return;
      }
      if (Clock::now() >= next_ping) {
        const std::string chunk = http_chunk(kPing);
        for (auto& [fd, s] : streams_) queue_locked(*s, chunk);
        next_ping = Clock::now() + std::chrono::milliseconds(options_.ping_interval_ms);
      }
      for (auto it = streams_.begin(); it != streams_.end();) {
        Stream& s = *it->second;
        while (!s.dead && !s.out.empty()) {
          const ssize_t n = ::send(s.fd, s.out.data(), s.out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
          if (n > 0) {
            s.out.erase(0, static_cast<size_t>(n));
          } else if (n < 0 && errno == EINTR) {
            continue;
          } else {
            if (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK) s.dead = true;
            break;
          }
        }
        if (s.dead) {
          ::close(s.fd);
          it = streams_.erase(it);
          continue;
        }
        // POLLIN: clients send nothing on a stream, so readable means closed (or junk to drop).
        fds.push_back(
            {s.fd, static_cast<short>(POLLIN | POLLRDHUP | (s.out.empty() ? 0 : POLLOUT)), 0});
        ++it;
      }
    }
    const auto wait =
        std::chrono::duration_cast<std::chrono::milliseconds>(next_ping - Clock::now());
    ::poll(fds.data(), fds.size(), static_cast<int>(std::max<int64_t>(0, wait.count())));
    if (fds[0].revents & POLLIN) {
      uint64_t v = 0;
      (void)!::read(wake_fd_, &v, sizeof v);
    }
    std::lock_guard<std::mutex> lock(mutex_);
    for (size_t i = 1; i < fds.size(); ++i) {
      if (!(fds[i].revents & (POLLIN | POLLRDHUP | POLLERR | POLLHUP))) continue;
      auto it = streams_.find(fds[i].fd);
      if (it == streams_.end()) continue;
      char junk[512];
      const ssize_t n = ::recv(fds[i].fd, junk, sizeof junk, MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR) ||
          (fds[i].revents & (POLLRDHUP | POLLERR | POLLHUP)))
        it->second->dead = true;
    }
  }
}

}  // namespace mpb::server
