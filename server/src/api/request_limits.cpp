// What a request may ask of the server before any handler runs (docs/server.md, "Limits"):
// byte ranges, body framing and size. Checked in the pre-routing handler, before the body is
// read; the body itself is read here too, counting decoded bytes.
#include <strings.h>

#include <cerrno>
#include <cstdlib>

#include "app.hpp"
#include "http_server.hpp"

namespace mpb::server {

namespace {

void refuse(httplib::Response& res, ErrorCode code, const std::string& message) {
  res.status = http_status(code);
  res.set_content(error_body(code, message), "application/json");
}

std::string megabytes(size_t bytes) {
  return std::to_string(bytes >> 20) + " MB";
}

bool is_static_get(const httplib::Request& req) {
  return (req.method == "GET" || req.method == "HEAD") && req.path.rfind("/api/", 0) != 0;
}

}  // namespace

void close_after(httplib::Response& res) {
  res.set_header("Connection", "close");
  HttpServer::close_after_response();
}

bool has_body(const httplib::Request& req) {
  return req.has_header("Transfer-Encoding") ||
         (req.has_header("Content-Length") && req.get_header_value("Content-Length") != "0");
}

bool check_request(const App& app, httplib::Request& req, httplib::Response& res) {
  // One range at most, and only on the dashboard's files. httplib answers a multi-range request
  // by building every part in memory (2,000 ranges of a 4.8 MB file: ~10 GB); API answers are
  // small and always sent whole (a server may ignore Range, RFC 9110 14.2).
  if (req.ranges.size() > 1) {
    const size_t n = req.ranges.size();
    req.ranges.clear();
    refuse(res, ErrorCode::range_not_satisfiable,
           "at most one byte range per request; got " + std::to_string(n));
    return false;
  }
  if (!is_static_get(req)) req.ranges.clear();

  const std::string te = req.get_header_value("Transfer-Encoding");
  if (!te.empty() && ::strcasecmp(te.c_str(), "chunked") != 0) {
    close_after(res);
    refuse(res, ErrorCode::bad_request,
           "Transfer-Encoding '" + te + "' is not supported (only chunked)");
    return false;
  }
  if (req.has_header("Content-Length")) {
    const std::string text = req.get_header_value("Content-Length");
    char* end = nullptr;
    errno = 0;
    const unsigned long long length = std::strtoull(text.c_str(), &end, 10);
    if (text.empty() || *end != '\0' || errno != 0 || text[0] == '-') {
      close_after(res);
      refuse(res, ErrorCode::bad_request, "Content-Length '" + text + "' is not a byte count");
      return false;
    }
    if (length > app.config.http.max_body_bytes) {
      // Refused before a byte of it is read; the connection closes, so the rest is never read.
      close_after(res);
      refuse(res, ErrorCode::payload_too_large,
             "the request body has " + std::to_string(length) +
                 " bytes; this server takes at "
                 "most " +
                 megabytes(app.config.http.max_body_bytes) + " (--max-body-mb)");
      return false;
    }
  } else if (te.empty() && (req.method == "POST" || req.method == "DELETE")) {
    // Without a length or chunked coding a request has no body (RFC 9112 6.3); httplib would
    // otherwise read until the client closes.
    req.set_header("Content-Length", "0");
  }
  return true;
}

bool read_body(const App& app, const httplib::Request& req, httplib::Response& res,
               const httplib::ContentReader& reader) {
  if (req.is_multipart_form_data()) {
    close_after(res);
    refuse(res, ErrorCode::unsupported_media,
           "multipart bodies are not taken; send the file's bytes as the body");
    return false;
  }
  // httplib hands this reader the body after removing chunked coding and gzip/deflate/br, so
  // the cap counts what the handler would hold in memory, whatever arrived on the wire.
  const size_t cap = app.config.http.max_body_bytes;
  std::string& body = const_cast<httplib::Request&>(req).body;  // httplib's own non-const local
  bool over = false;
  const bool ok = reader([&](const char* data, size_t n) {
    if (n > cap - body.size()) {
      over = true;
      return false;
    }
    body.append(data, n);
    return true;
  });
  if (over || HttpServer::body_over_limit()) {
    close_after(res);
    body.clear();
    body.shrink_to_fit();
    refuse(res, ErrorCode::payload_too_large,
           "the request body is larger than " + megabytes(cap) + " after decoding (--max-body-mb)");
    return false;
  }
  if (!ok) {
    close_after(res);
    const int status = res.status >= 400 ? res.status : 400;
    refuse(res, code_for_status(status),
           status == 415 ? "the body's Content-Encoding is not supported"
                         : "the request body could not be read (truncated, too slow or badly "
                           "encoded)");
    res.status = status;
    return false;
  }
  return true;
}

}  // namespace mpb::server
