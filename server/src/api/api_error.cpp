#include "mpbench/server/api_error.hpp"

#include <nlohmann/json.hpp>

namespace mpb::server {

int http_status(ErrorCode code) {
  switch (code) {
    case ErrorCode::bad_request:
      return 400;
    case ErrorCode::unauthorized:
      return 401;
    case ErrorCode::forbidden:
      return 403;
    case ErrorCode::not_found:
      return 404;
    case ErrorCode::conflict:
      return 409;
    case ErrorCode::payload_too_large:
      return 413;
    case ErrorCode::unprocessable:
      return 422;
    case ErrorCode::internal:
      return 500;
  }
  return 500;
}

const char* code_name(ErrorCode code) {
  switch (code) {
    case ErrorCode::bad_request:
      return "bad_request";
    case ErrorCode::unauthorized:
      return "unauthorized";
    case ErrorCode::forbidden:
      return "forbidden";
    case ErrorCode::not_found:
      return "not_found";
    case ErrorCode::conflict:
      return "conflict";
    case ErrorCode::payload_too_large:
      return "payload_too_large";
    case ErrorCode::unprocessable:
      return "unprocessable";
    case ErrorCode::internal:
      return "internal";
  }
  return "internal";
}

ErrorCode code_for_status(int status) {
  switch (status) {
    case 401:
      return ErrorCode::unauthorized;
    case 403:
      return ErrorCode::forbidden;
    case 404:
      return ErrorCode::not_found;
    case 409:
      return ErrorCode::conflict;
    case 413:
      return ErrorCode::payload_too_large;
    case 422:
      return ErrorCode::unprocessable;
    default:
      return status < 500 ? ErrorCode::bad_request : ErrorCode::internal;
  }
}

std::string error_body(ErrorCode code, const std::string& message) {
  return nlohmann::json{{"error", {{"code", code_name(code)}, {"message", message}}}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace mpb::server
