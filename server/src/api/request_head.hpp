#pragma once
// What the connection layer needs to know of a request head before httplib parses it: its
// request line and the few headers that decide how the connection goes on (http_server.cpp).
#include <cstdint>
#include <string>
#include <string_view>

namespace mpb::server {

struct RequestHead {
  std::string method;
  std::string path;  // the target without its query
  std::string version;
  uint64_t content_length = 0;  // 0 without a Content-Length
  bool chunked = false;         // any Transfer-Encoding
  bool has_range = false;
  bool keep_alive = true;  // false: "Connection: close", or HTTP/1.0 without keep-alive
};

// `head` runs from the request line to the blank line that ends the headers.
RequestHead scan_head(std::string_view head);

}  // namespace mpb::server
