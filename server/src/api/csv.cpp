#include "mpbench/server/csv.hpp"

#include <cmath>

#include "mpbench/db/trials.hpp"

namespace mpb::server {

namespace {

std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_boolean()) return v.get<bool>() ? "true" : "false";
  if (v.is_string()) return quote(v.get<std::string>());
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (!std::isfinite(d)) return "";
    return v.dump();  // shortest text that reads back as the same double
  }
  return quote(v.dump());
}

// Nested values flattened into their own columns.
const char* const kVectors[] = {"start", "goal"};
const char* const kEcs[] = {"density", "clutter", "structure"};

}  // namespace

std::vector<std::string> csv_columns() {
  std::vector<std::string> cols = {"id", "experiment_id", "experiment", "map_id", "map_uid"};
  for (const auto& c : db::trial_columns()) cols.emplace_back(c.name);
  for (const char* e : kEcs) cols.push_back(std::string("ecs_") + e);
  for (const char* v : kVectors)
    for (const char* axis : {"_x", "_y", "_z"}) cols.push_back(std::string(v) + axis);
  return cols;
}

std::string csv_header() {
  std::string out;
  for (const auto& c : csv_columns()) out += (out.empty() ? "" : ",") + c;
  return out + "\n";
}

std::string csv_row(const nlohmann::json& trial) {
  std::string out;
  auto add = [&](const std::string& s) {
    if (!out.empty()) out += ',';
    out += s;
  };
  // The first five columns, then the scalar columns: straight from the object.
  const auto cols = csv_columns();
  const size_t scalar_end = 5 + db::trial_columns().size();
  for (size_t i = 0; i < scalar_end; ++i) {
    auto it = trial.find(cols[i]);
    out += i == 0 ? "" : ",";
    out += it == trial.end() ? "" : cell(*it);
  }
  const auto ecs = trial.value("ecs", nlohmann::json::object());
  for (const char* e : kEcs) add(ecs.is_object() && ecs.contains(e) ? cell(ecs[e]) : "");
  for (const char* v : kVectors) {
    const auto vec = trial.value(v, nlohmann::json::array());
    for (size_t k = 0; k < 3; ++k) add(vec.is_array() && vec.size() == 3 ? cell(vec[k]) : "");
  }
  return out + "\n";
}

}  // namespace mpb::server
