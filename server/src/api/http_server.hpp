#pragma once
// The HTTP front (docs/server.md, "Connections"): cpp-httplib parses and routes requests, but
// this class owns the connections. httplib 0.11 gives every connection a pool thread for its
// whole life, so idle keep-alive connections, clients dribbling their headers and event streams
// each hold one, and a few dozen of them stall the server. Here one poller thread (epoll) holds
// every connection between requests and reads each request head under a deadline; only a
// connection whose head has fully arrived goes to a pool thread, for one request.
// Eigen before httplib: httplib pulls in <resolv.h>, whose macro `_res` breaks Eigen's headers.
#include <Eigen/Dense>
// (keep this order)
#include <httplib.h>

#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "mpbench/server/config.hpp"

namespace mpb::server {

class HttpServer : public httplib::Server {
 public:
  explicit HttpServer(const HttpLimits& limits);
  ~HttpServer() override;
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds (port 0: any free port), raises the listen backlog and starts the poller and the pool.
  // Returns the port, or -1 when the address cannot be bound.
  int bind(const std::string& host, int port);
  // Accepts connections until stop().
  void run();
  // Stops accepting, shuts every connection down and joins the threads (a handler still
  // computing is waited for: the caller bounds that, see serve.cpp).
  void stop();
  // A plain GET of `path` (no body, no Range; any query) is answered by the poller thread
  // itself with body() as JSON, without waiting for a request thread: a liveness probe then
  // says whether the server is up, not how busy its handlers are. body() must be cheap and
  // must not block. Call before bind().
  void answer_on_poller(const std::string& path, std::function<std::string()> body);
  // Open connections (poller and pool), and requests being served now, for /api/health.
  size_t connections() const;
  size_t requests_in_flight() const;

  // Called on a pool thread while it serves a request (from a handler or a content provider):
  // Hands the connection's socket to the caller, who then owns it; httplib must not write to
  // it after the current callback returns false. -1 when not called on a request.
  static int take_socket();
  // The connection is closed after the current response (e.g. a request body left unread).
  static void close_after_response();
  // True when the current request's raw body went past max_body_bytes and reading stopped.
  static bool body_over_limit();

 private:
  bool process_and_close_socket(socket_t sock) override;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace mpb::server
