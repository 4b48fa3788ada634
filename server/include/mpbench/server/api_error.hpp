#pragma once
// The one error type of the HTTP layer. Handlers throw it; the route wrapper turns it (and
// anything else) into {"error":{"code","message"}} with the status of its code.
#include <stdexcept>
#include <string>

namespace mpb::server {

enum class ErrorCode {
  bad_request,            // 400: malformed JSON, bad query parameter
  unauthorized,           // 401: missing or wrong bearer token
  forbidden,              // 403
  not_found,              // 404
  request_timeout,        // 408: the request head did not arrive in time
  conflict,               // 409: e.g. cancelling a finished experiment
  payload_too_large,      // 413: body above --max-body-mb (after decoding)
  unsupported_media,      // 415: a body the server does not take (multipart, unknown encoding)
  range_not_satisfiable,  // 416: more than one byte range, or a range past the end
  unprocessable,          // 422: parses but is refused (bad spec, garbage point cloud)
  headers_too_large,      // 431
  internal,               // 500
  unavailable,            // 503: at a capacity limit (connections, event streams); retry later
};

struct ApiError : std::runtime_error {
  ApiError(ErrorCode code, const std::string& message) : std::runtime_error(message), code(code) {}
  ErrorCode code;
};

int http_status(ErrorCode code);
const char* code_name(ErrorCode code);
// The code for an HTTP status (for errors httplib raises itself, such as 413 or 404).
ErrorCode code_for_status(int status);
// {"error":{"code":...,"message":...}} as text.
std::string error_body(ErrorCode code, const std::string& message);

}  // namespace mpb::server
