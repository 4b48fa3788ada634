#pragma once
// Server-sent events without a thread per client: the job queue publishes, one writer thread
// writes every event to every open `GET /api/events` connection (non-blocking sockets, one
// poll(2) over all of them). The HTTP layer hands each stream's socket over once the response
// headers are sent (HttpServer::take_socket), so a listening dashboard tab holds no HTTP thread.
// At most `max_streams` streams are open; the handler answers 503 beyond. A client that stops
// reading is disconnected once `max_pending_bytes` wait for it (EventSource then reconnects and
// the page reloads its state), so a stalled tab never blocks a publisher or grows memory.
#include <condition_variable>
#include <cstddef>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

namespace mpb::server {

struct Event {
  std::string name;  // "progress" or "experiment"
  std::string data;  // one line of JSON
};

struct EventHubOptions {
  size_t max_streams = 256;
  size_t max_pending_bytes = 1u << 20;
  int ping_interval_ms = 15000;  // a comment line keeps proxies from closing an idle stream
};

class EventHub {
 public:
  explicit EventHub(EventHubOptions options = {});
  ~EventHub();
  EventHub(const EventHub&) = delete;
  EventHub& operator=(const EventHub&) = delete;

  // Takes a connection whose `200 text/event-stream` chunked response head has been sent and
  // streams to it from now on (the hub closes it). False when the hub is full or closed: the
  // caller keeps the socket.
  bool adopt(int fd);
  // Queues the event for every open stream.
  void publish(const Event& e);
  // Ends every stream and refuses new ones (server shutdown).
  void close();
  size_t streams() const;
  bool full() const;
  const EventHubOptions& options() const { return options_; }

 private:
  struct Stream;
  void run();
  void wake();
  void queue_locked(Stream& s, const std::string& chunk);

  EventHubOptions options_;
  mutable std::mutex mutex_;
  std::map<int, std::unique_ptr<Stream>> streams_;  // by socket
  bool closed_ = false;
  int wake_fd_ = -1;
  std::thread writer_;
};

// `text` as one chunk of HTTP/1.1 chunked transfer coding.
std::string http_chunk(const std::string& text);

}  // namespace mpb::server
