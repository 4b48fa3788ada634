#include "http_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <strings.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <functional>
#include <mutex>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <vector>

#include "mpbench/server/api_error.hpp"
#include "request_head.hpp"

namespace mpb::server {

namespace {

using Clock = std::chrono::steady_clock;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

// Milliseconds until `deadline`, capped by `cap` (>= 0).
int wait_ms(Clock::time_point deadline, Clock::duration cap) {
  const auto left = std::min(deadline - Clock::now(), cap);
  if (left <= Clock::duration::zero()) return 0;
  return static_cast<int>(std::chrono::ceil<std::chrono::milliseconds>(left).count());
}

struct Endpoint {
  std::string ip;
  int port = 0;
};

Endpoint endpoint_of(int fd, bool peer) {
  sockaddr_storage addr{};
  socklen_t len = sizeof addr;
  const int rc = peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&addr), &len)
                      : ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  Endpoint e;
  if (rc != 0) return e;
  char text[INET6_ADDRSTRLEN] = "";
  if (addr.ss_family == AF_INET) {
    const auto* a = reinterpret_cast<const sockaddr_in*>(&addr);
    ::inet_ntop(AF_INET, &a->sin_addr, text, sizeof text);
    e.port = ntohs(a->sin_port);
  } else if (addr.ss_family == AF_INET6) {
    const auto* a = reinterpret_cast<const sockaddr_in6*>(&addr);
    ::inet_ntop(AF_INET6, &a->sin6_addr, text, sizeof text);
    e.port = ntohs(a->sin6_port);
  }
  e.ip = text;
  return e;
}

// A response written straight to the socket by the poller (no handler involved).
void send_error(int fd, int status, const char* reason, const std::string& message) {
  const std::string body = error_body(code_for_status(status), message);
  const std::string text =
      "HTTP/1.1 " + std::to_string(status) + " " + reason +
      "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
      "\r\nConnection: close\r\n\r\n" + body;
  (void)::send(fd, text.data(), text.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
}

constexpr int kRequestThreadNice = 5;

// How long a closing connection is drained (see HttpServer::Impl::linger) and how much of it.
constexpr double kLingerSeconds = 2;
constexpr size_t kLingerBytes = 16u << 20;

struct Connection {
  int fd = -1;
  uint32_t generation = 0;  // epoll key = fd + generation, so a reused fd number is not confused
  Endpoint remote, local;
  std::string in;     // received, not yet consumed by httplib
  size_t in_pos = 0;  // first unconsumed byte of `in`
  bool in_poller = true;
  bool head_started = false;  // a byte of the next request has arrived
  bool draining = false;      // response sent, FIN sent: reading what the client still sends
  size_t drained = 0;
  Clock::time_point deadline;
  int served = 0;
  // Per request, on the pool thread.
  size_t head_bytes = 0;  // bytes of `in` (from in_pos) that are the request head
  size_t delivered = 0;   // bytes handed to httplib in this request
  Clock::time_point body_deadline, response_deadline;
  bool taken = false, close_after = false, body_over = false;

  size_t buffered() const { return in.size() - in_pos; }
  // Offset (from in_pos) just past the blank line ending the head, or 0 while incomplete.
  size_t head_end() const {
    const auto at = in.find("\r\n\r\n", in_pos);
    return at == std::string::npos ? 0 : at + 4 - in_pos;
  }
  void compact() {
    if (in_pos > 0 && (in_pos == in.size() || in_pos > 32768)) {
      in.erase(0, in_pos);
      in_pos = 0;
    }
  }
};

thread_local Connection* tl_current = nullptr;

// httplib's view of one request on a connection: the head comes from the buffer the poller
// filled; the body is read under the request's body deadline and the per-read timeout.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(Connection& c, const HttpLimits& limits) : c_(c), limits_(limits) {}

  bool is_readable() const override { return c_.buffered() > 0 || wait(POLLIN); }
  bool is_writable() const override { return wait(POLLOUT); }

  ssize_t read(char* ptr, size_t size) override {
    if (c_.buffered() == 0 && !fill()) return -1;
    const size_t n = std::min(size, c_.buffered());
    std::memcpy(ptr, c_.in.data() + c_.in_pos, n);
    c_.in_pos += n;
    c_.delivered += n;
    c_.compact();
    return static_cast<ssize_t>(n);
  }

  ssize_t write(const char* ptr, size_t size) override {
    if (!wait(POLLOUT)) return -1;
    const ssize_t n = ::send(c_.fd, ptr, size, MSG_NOSIGNAL);
    return n < 0 ? -1 : n;
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.remote.ip;
    port = c_.remote.port;
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    ip = c_.local.ip;
    port = c_.local.port;
  }
  socket_t socket() const override { return c_.fd; }

 private:
  bool wait(short events) const {
    const bool reading = events == POLLIN;
    const auto io = seconds(limits_.io_timeout_s);
    const int ms = wait_ms(reading ? c_.body_deadline : c_.response_deadline, io);
    pollfd p{c_.fd, events, 0};
    int rc = 0;
    do {
      rc = ::poll(&p, 1, ms);
    } while (rc < 0 && errno == EINTR);
    return rc > 0;
  }

  // Receives more body bytes into the buffer; false on timeout, EOF, error or the body cap.
  bool fill() {
    const size_t body_so_far = c_.delivered > c_.head_bytes ? c_.delivered - c_.head_bytes : 0;
    if (body_so_far >= limits_.max_body_bytes) {
      c_.body_over = true;
      return false;
    }
    if (!wait(POLLIN)) return false;
    char buf[16384];
    ssize_t n = 0;
    do {
      n = ::recv(c_.fd, buf, sizeof buf, 0);
    } while (n < 0 && errno == EINTR);
    if (n <= 0) return false;
    c_.in.append(buf, static_cast<size_t>(n));
    return true;
  }

  Connection& c_;
  const HttpLimits& limits_;
};

// httplib's accept loop hands each accepted socket to the task queue; this one runs the hand-off
// (registering the socket with the poller) on the accept thread itself.
class InlineQueue final : public httplib::TaskQueue {
 public:
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};

}  // namespace

struct HttpServer::Impl {
  explicit Impl(HttpServer& s, const HttpLimits& l) : server(s), limits(l) {}

  HttpServer& server;
  HttpLimits limits;
  int epoll_fd = -1;
  int wake_fd = -1;
  std::atomic<bool> stopping{false};
  std::atomic<size_t> in_flight{0};
  std::string fast_path;  // answer_on_poller; set before bind()
  std::function<std::string()> fast_body;
  std::thread poller;
  std::vector<std::thread> pool;

  mutable std::mutex mutex;  // guards connections and each connection's in_poller
  std::unordered_map<uint64_t, std::unique_ptr<Connection>> connections;
  uint32_t next_generation = 1;

  std::mutex queue_mutex;
  std::condition_variable queue_cv;
  std::deque<Connection*> ready;

  static uint64_t key(const Connection& c) {
    return (static_cast<uint64_t>(c.generation) << 32) | static_cast<uint32_t>(c.fd);
  }

  void arm(Connection& c, int op) {
    epoll_event ev{};
    ev.events = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
    ev.data.u64 = key(c);
    ::epoll_ctl(epoll_fd, op, c.fd, &ev);
  }

  void adopt(int fd) {
    if (stopping) {
      ::close(fd);
      return;
    }
    int one = 1;
    ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    auto c = std::make_unique<Connection>();
    c->fd = fd;
    c->remote = endpoint_of(fd, true);
    c->local = endpoint_of(fd, false);
    c->deadline = Clock::now() + seconds(limits.head_timeout_s);
    std::lock_guard<std::mutex> lock(mutex);
    if (connections.size() >= static_cast<size_t>(limits.max_connections)) {
      send_error(fd, 503, "Service Unavailable",
                 "the server has " + std::to_string(connections.size()) +
                     " open connections, its limit; retry later");
      ::shutdown(fd, SHUT_WR);
      ::close(fd);
      return;
    }
    c->generation = next_generation++;
    Connection& ref = *c;
    connections.emplace(key(ref), std::move(c));
    arm(ref, EPOLL_CTL_ADD);
  }

  // Removes the connection; closes its socket unless someone took it.
  void drop(Connection& c) {
    const int fd = c.fd;
    const bool taken = c.taken;
    std::lock_guard<std::mutex> lock(mutex);
    if (!taken) {
      ::shutdown(fd, SHUT_RDWR);
      ::close(fd);
    }
    connections.erase(key(c));
  }

  // Closing after a response while the client may still be sending (a refused body, a head
  // cut off): closing at once would make the kernel answer with RST and drop the response the
  // client has not read yet. So: FIN now, read and discard for a moment, then close.
  void linger(Connection& c) {
    ::shutdown(c.fd, SHUT_WR);
    c.draining = true;
    c.in.clear();
    c.in_pos = 0;
    c.deadline = Clock::now() + seconds(kLingerSeconds);
    hand_to_poller(c);
  }

  // A pool thread gives the connection back to the poller. Re-armed under the lock the poller
  // takes to look the event up, so the re-arm visibly happens before the poller may drop (close)
  // the connection: TSan (GCC 12) orders epoll_ctl with epoll_wait only for EPOLL_CTL_ADD.
  void hand_to_poller(Connection& c) {
    std::lock_guard<std::mutex> lock(mutex);
    c.in_poller = true;
    arm(c, EPOLL_CTL_MOD);
  }

  void drain(Connection& c) {
    char buf[16384];
    for (;;) {
      const ssize_t n = ::recv(c.fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) {
        c.drained += static_cast<size_t>(n);
        if (c.drained > kLingerBytes) break;
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        arm(c, EPOLL_CTL_MOD);
        return;
      }
      break;
    }
    drop(c);  // the client closed too (or sent too much)
  }

  void dispatch(Connection& c) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      c.in_poller = false;
    }
    {
      std::lock_guard<std::mutex> lock(queue_mutex);
      ready.push_back(&c);
    }
    queue_cv.notify_one();
  }

  // The poller's part of a connection: read what arrived; dispatch once the head is complete.
  void on_readable(Connection& c) {
    if (c.draining) {
      drain(c);
      return;
    }
    char buf[16384];
    for (;;) {
      const ssize_t n = ::recv(c.fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) {
        if (!c.head_started) {
          c.head_started = true;
          c.deadline = Clock::now() + seconds(limits.head_timeout_s);
        }
        c.in.append(buf, static_cast<size_t>(n));
        if (c.head_end() || c.buffered() > limits.max_head_bytes) break;
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      drop(c);  // EOF or a socket error
      return;
    }
    while (const size_t end = c.head_end()) {
      switch (answer_here(c, end)) {
        case Answered::no:
          dispatch(c);
          return;
        case Answered::closed:
          return;
        case Answered::yes:
          continue;  // a pipelined request may follow
      }
    }
    if (c.buffered() > limits.max_head_bytes) {
      send_error(c.fd, 431, "Request Header Fields Too Large",
                 "the request line and headers exceed " + std::to_string(limits.max_head_bytes) +
                     " bytes");
      linger(c);
    } else {
      if (c.buffered() == 0) {
        c.head_started = false;
        c.deadline = Clock::now() + seconds(limits.idle_timeout_s);
      }
      arm(c, EPOLL_CTL_MOD);
    }
  }

  enum class Answered { no, yes, closed };
  // The fast path (answer_on_poller): a plain GET of that path is answered right here.
  Answered answer_here(Connection& c, size_t head_end) {
    if (!fast_body) return Answered::no;
    const RequestHead head = scan_head(std::string_view(c.in).substr(c.in_pos, head_end));
    if (head.method != "GET" || head.path != fast_path || head.chunked || head.content_length ||
        head.has_range)
      return Answered::no;
    const std::string body = fast_body();
    const std::string response =
        "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nCache-Control: no-store\r\n"
        "Content-Length: " +
        std::to_string(body.size()) + "\r\n" +
        (head.keep_alive ? "Keep-Alive: timeout=5, max=1000\r\n" : "Connection: close\r\n") +
        "\r\n" + body;
    c.in_pos += head_end;
    c.compact();
    ++c.served;
    const ssize_t n = ::send(c.fd, response.data(), response.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (n != static_cast<ssize_t>(response.size())) {  // a full socket buffer: give up on it
      drop(c);
      return Answered::closed;
    }
    if (!head.keep_alive || c.served >= limits.keep_alive_requests) {
      linger(c);
      return Answered::closed;
    }
    c.head_started = c.buffered() > 0;
    c.deadline = Clock::now() + seconds(limits.head_timeout_s);
    return Answered::yes;
  }

  // Closes connections whose head or keep-alive deadline passed (poller thread).
  void sweep() {
    const auto now = Clock::now();
    std::vector<Connection*> expired;
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (auto& [k, c] : connections)
        if (c->in_poller && c->deadline <= now) expired.push_back(c.get());
    }
    for (Connection* c : expired) {
      if (c->head_started && !c->draining) {
        char limit[32];
        std::snprintf(limit, sizeof limit, "%g", limits.head_timeout_s);
        send_error(c->fd, 408, "Request Timeout",
                   std::string("the request head did not arrive within ") + limit + " s");
        linger(*c);
      } else {
        drop(*c);
      }
    }
  }

  void poll_loop() {
    std::vector<epoll_event> events(256);
    auto next_sweep = Clock::now();
    while (!stopping) {
      const int n = ::epoll_wait(epoll_fd, events.data(), static_cast<int>(events.size()), 100);
      for (int i = 0; i < n; ++i) {
        if (events[i].data.u64 == 0) {
          uint64_t v = 0;
          (void)!::read(wake_fd, &v, sizeof v);
          continue;
        }
        Connection* c = nullptr;
        {
          std::lock_guard<std::mutex> lock(mutex);
          auto it = connections.find(events[i].data.u64);
          if (it != connections.end() && it->second->in_poller) c = it->second.get();
        }
        if (c) on_readable(*c);
      }
      if (Clock::now() >= next_sweep) {
        sweep();
        next_sweep = Clock::now() + std::chrono::milliseconds(100);
      }
    }
  }

  // One request on a pool thread, then back to the poller (keep-alive) or closed.
  void serve(Connection& c) {
    c.head_bytes = c.head_end();
    const RequestHead head = scan_head(std::string_view(c.in).substr(c.in_pos, c.head_bytes));
    c.delivered = 0;
    c.body_deadline = Clock::now() + seconds(limits.body_timeout_s);
    // A client reading a byte now and then would otherwise hold its request thread for ever.
    c.response_deadline = c.body_deadline + seconds(limits.response_timeout_s);
    c.close_after = c.body_over = false;
    const bool last = c.served + 1 >= limits.keep_alive_requests || stopping;
    bool closed = false;
    bool ok = false;
    {
      ConnectionStream stream(c, limits);
      tl_current = &c;
      ++in_flight;
      try {
        ok = server.process_request(stream, last, closed, nullptr);
      } catch (...) {
        ok = false;  // httplib catches handler exceptions; this is a failure of its own
      }
      --in_flight;
      tl_current = nullptr;
    }
    ++c.served;
    if (c.taken || !ok || stopping) {
      drop(c);
      return;
    }
    // A body the request was answered without reading (a 401 before routing, say) would be read
    // as the next request: such a connection, and any chunked one, is closed instead.
    const bool body_unread = head.chunked || c.delivered < c.head_bytes + head.content_length;
    if (closed || last || c.close_after || c.body_over || body_unread) {
      linger(c);
      return;
    }
    c.compact();
    c.head_started = c.buffered() > 0;
    if (c.head_end()) {  // a pipelined request is already here
      dispatch(c);
      return;
    }
    c.deadline =
        Clock::now() + seconds(c.head_started ? limits.head_timeout_s : limits.idle_timeout_s);
    hand_to_poller(c);
  }

  void pool_loop() {
    // Below the poller's priority (Linux nice values are per thread): when the request threads
    // keep every core busy, the poller still accepts and answers probes at once.
    ::setpriority(PRIO_PROCESS, static_cast<id_t>(::gettid()), kRequestThreadNice);
    for (;;) {
      Connection* c = nullptr;
      {
        std::unique_lock<std::mutex> lock(queue_mutex);
        queue_cv.wait(lock, [&] { return stopping || !ready.empty(); });
        if (ready.empty()) return;
        c = ready.front();
        ready.pop_front();
      }
      serve(*c);
    }
  }

  void start() {
    epoll_fd = ::epoll_create1(EPOLL_CLOEXEC);
    wake_fd = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    epoll_event ev{};
    ev.events = EPOLLIN;
    ev.data.u64 = 0;  // generations start at 1, so no connection has key 0
    ::epoll_ctl(epoll_fd, EPOLL_CTL_ADD, wake_fd, &ev);
    poller = std::thread([this] { poll_loop(); });
    for (int i = 0; i < std::max(1, limits.threads); ++i)
      pool.emplace_back([this] { pool_loop(); });
  }

  void stop() {
    if (stopping.exchange(true)) return;
    {
      // Every blocked read or write returns at once; handlers still computing finish.
      std::lock_guard<std::mutex> lock(mutex);
      for (auto& [k, c] : connections) ::shutdown(c->fd, SHUT_RDWR);
    }
    const uint64_t one = 1;
    if (wake_fd >= 0) (void)!::write(wake_fd, &one, sizeof one);
    queue_cv.notify_all();
    if (poller.joinable()) poller.join();
    for (auto& t : pool)
      if (t.joinable()) t.join();
    pool.clear();
    // Connections still queued when the pool stopped, and those in the poller.
    std::lock_guard<std::mutex> lock(mutex);
    for (auto& [k, c] : connections)
      if (!c->taken) ::close(c->fd);
    connections.clear();
    ready.clear();
    if (epoll_fd >= 0) ::close(epoll_fd);
    if (wake_fd >= 0) ::close(wake_fd);
    epoll_fd = wake_fd = -1;
  }
};

HttpServer::HttpServer(const HttpLimits& limits) : impl_(std::make_unique<Impl>(*this, limits)) {
  new_task_queue = [] { return new InlineQueue(); };
  set_payload_max_length(limits.max_body_bytes);
  set_keep_alive_max_count(static_cast<size_t>(std::max(1, limits.keep_alive_requests)));
  const auto io_s = static_cast<time_t>(std::max(1.0, limits.io_timeout_s));
  set_read_timeout(io_s);
  set_write_timeout(io_s);
  // Responses are written as headers then body; without TCP_NODELAY a small response waits for
  // the client's delayed ACK (~40 ms).
  set_tcp_nodelay(true);
}

HttpServer::~HttpServer() {
  stop();
}

int HttpServer::bind(const std::string& host, int port) {
  int bound = port;
  if (port == 0) {
    bound = bind_to_any_port(host);
  } else if (!bind_to_port(host, port)) {
    bound = -1;
  }
  if (bound < 0) return -1;
  // listen(2) on a listening socket only changes its backlog (Linux).
  ::listen(svr_sock_, impl_->limits.backlog);
  impl_->start();
  return bound;
}

void HttpServer::run() {
  listen_after_bind();
}

void HttpServer::stop() {
  httplib::Server::stop();
  impl_->stop();
}

size_t HttpServer::connections() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  return impl_->connections.size();
}

void HttpServer::answer_on_poller(const std::string& path, std::function<std::string()> body) {
  impl_->fast_path = path;
  impl_->fast_body = std::move(body);
}

size_t HttpServer::requests_in_flight() const {
  return impl_->in_flight;
}

bool HttpServer::process_and_close_socket(socket_t sock) {
  impl_->adopt(sock);
  return true;
}

int HttpServer::take_socket() {
  if (!tl_current) return -1;
  tl_current->taken = true;
  return tl_current->fd;
}

void HttpServer::close_after_response() {
  if (tl_current) tl_current->close_after = true;
}

bool HttpServer::body_over_limit() {
  return tl_current && tl_current->body_over;
}

}  // namespace mpb::server
