#include "request_head.hpp"

#include <strings.h>

#include <cstdlib>

namespace mpb::server {

namespace {

bool named(std::string_view name, const char* expected) {
  const std::string_view e(expected);
  return name.size() == e.size() && ::strncasecmp(name.data(), expected, e.size()) == 0;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

RequestHead scan_head(std::string_view head) {
  RequestHead h;
  const size_t line_end = head.find("\r\n");
  const std::string_view line = head.substr(0, line_end);
  const size_t sp1 = line.find(' ');
  const size_t sp2 = sp1 == std::string_view::npos ? sp1 : line.find(' ', sp1 + 1);
  if (sp2 != std::string_view::npos) {
    h.method = line.substr(0, sp1);
    const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
    h.path = target.substr(0, target.find('?'));
    h.version = line.substr(sp2 + 1);
  }
  bool keep_alive_asked = false, close_asked = false;
  size_t at = line_end;
  while (at != std::string_view::npos && at + 2 < head.size()) {
    const size_t end = head.find("\r\n", at + 2);
    const std::string_view header = head.substr(at + 2, end - at - 2);
    const size_t colon = header.find(':');
    if (colon != std::string_view::npos) {
      const std::string_view name = trimmed(header.substr(0, colon));
      const std::string_view value = trimmed(header.substr(colon + 1));
      if (named(name, "content-length")) {
        h.content_length = std::strtoull(std::string(value).c_str(), nullptr, 10);
      } else if (named(name, "transfer-encoding")) {
        h.chunked = true;
      } else if (named(name, "range")) {
        h.has_range = true;
      } else if (named(name, "connection")) {
        close_asked |= named(value, "close");
        keep_alive_asked |= named(value, "keep-alive");
      }
    }
    at = end;
  }
  h.keep_alive = !close_asked && (h.version != "HTTP/1.0" || keep_alive_asked);
  return h;
}

}  // namespace mpb::server
