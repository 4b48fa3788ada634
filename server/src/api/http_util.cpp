#include <cerrno>
#include <cstdlib>

#include "app.hpp"
#include "mpbench/core/number_list.hpp"

namespace mpb::server {

std::string json_text(const nlohmann::json& body) {
  return body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void send_json(httplib::Response& res, const nlohmann::json& body, int status) {
  res.status = status;
  res.set_content(json_text(body), "application/json");
}

nlohmann::json parse_body(const httplib::Request& req) {
  if (req.body.empty()) throw ApiError(ErrorCode::bad_request, "the request needs a JSON body");
  try {
    return nlohmann::json::parse(req.body);
  } catch (const nlohmann::json::exception& e) {  // out_of_range too: a number like 1e999
    throw ApiError(ErrorCode::bad_request, std::string("malformed JSON: ") + e.what());
  }
}

int64_t path_id(const httplib::Request& req, size_t index) {
  if (req.matches.size() <= index) throw ApiError(ErrorCode::bad_request, "missing id");
  const std::string s = req.matches[index].str();
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  // The pattern admits digits only; an id too large for 64 bits cannot exist.
  if (errno != 0 || *end != '\0') throw ApiError(ErrorCode::not_found, "no object with id " + s);
  return v;
}

int64_t query_int(const httplib::Request& req, const std::string& name, int64_t fallback,
                  int64_t min, int64_t max) {
  if (!req.has_param(name)) return fallback;
  const std::string s = req.get_param_value(name);
  // The strict grammar of every number (core/number_list.hpp): no spaces, no hex.
  const auto v = parse_integer(s, min, max);
  if (!v)
    throw ApiError(ErrorCode::bad_request, "query parameter '" + name +
                                               "' must be an integer in [" + std::to_string(min) +
                                               ", " + std::to_string(max) + "], got '" + s + "'");
  return *v;
}

double query_number(const httplib::Request& req, const std::string& name, double fallback) {
  if (!req.has_param(name)) return fallback;
  const std::string s = req.get_param_value(name);
  const auto v = parse_number_list(s);
  if (!v || v->size() != 1)
    throw ApiError(ErrorCode::bad_request,
                   "query parameter '" + name + "' must be a finite number, got '" + s + "'");
  return v->front();
}

std::string query_str(const httplib::Request& req, const std::string& name) {
  return req.has_param(name) ? req.get_param_value(name) : std::string();
}

}  // namespace mpb::server
