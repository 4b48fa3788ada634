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
    case ErrorCode::request_timeout:
      return 408;
    case ErrorCode::conflict:
      return 409;
    case ErrorCode::payload_too_large:
      return 413;
    case ErrorCode::unsupported_media:
      return 415;
    case ErrorCode::range_not_satisfiable:
      return 416;
    case ErrorCode::unprocessable:
      return 422;
    case ErrorCode::headers_too_large:
      return 431;
    case ErrorCode::internal:
      return 500;
    case ErrorCode::unavailable:
      return 503;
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
    case ErrorCode::request_timeout:
      return "request_timeout";
    case ErrorCode::conflict:
      return "conflict";
    case ErrorCode::payload_too_large:
      return "payload_too_large";
    case ErrorCode::unsupported_media:
      return "unsupported_media";
    case ErrorCode::range_not_satisfiable:
      return "range_not_satisfiable";
    case ErrorCode::unprocessable:
      return "unprocessable";
    case ErrorCode::headers_too_large:
      return "headers_too_large";
    case ErrorCode::internal:
      return "internal";
    case ErrorCode::unavailable:
      return "unavailable";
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
    case 408:
      return ErrorCode::request_timeout;
    case 409:
      return ErrorCode::conflict;
    case 413:
      return ErrorCode::payload_too_large;
    case 415:
      return ErrorCode::unsupported_media;
    case 416:
      return ErrorCode::range_not_satisfiable;
    case 422:
      return ErrorCode::unprocessable;
    case 431:
      return ErrorCode::headers_too_large;
    case 503:
      return ErrorCode::unavailable;
    default:
      return status < 500 ? ErrorCode::bad_request : ErrorCode::internal;
  }
}

std::string error_body(ErrorCode code, const std::string& message) {
  return nlohmann::json{{"error", {{"code", code_name(code)}, {"message", message}}}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace mpb::server
