#include "mpbench/server/csv.hpp"

#include <cmath>
#include <cstdio>
#include <string_view>

#include "mpbench/experiment/trial_record.hpp"

namespace mpb::server {

namespace {

// A text cell a spreadsheet would run as a formula (=, +, -, @, or a leading tab/CR) gets a
// leading apostrophe (OWASP's CSV injection advice): a spec named =HYPERLINK(...) stays text.
std::string defuse(const std::string& s) {
  if (!s.empty() && std::string_view("=+-@\t\r").find(s[0]) != std::string_view::npos)
    return "'" + s;
  return s;
}

std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\r\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + '"';
}

std::string cell(const FlatValue& v) {
  if (std::holds_alternative<std::monostate>(v)) return "";
  if (auto b = std::get_if<bool>(&v)) return *b ? "true" : "false";
  if (auto i = std::get_if<int64_t>(&v)) return std::to_string(*i);
  if (auto d = std::get_if<double>(&v)) {
    if (!std::isfinite(*d)) return "";
    return nlohmann::json(*d).dump();  // shortest text that reads back as the same double
  }
  return quote(defuse(std::get<std::string>(v)));  // text only: numbers are never defused
}

constexpr const char* kLead[] = {"id", "experiment_id", "map_id"};

}  // namespace

std::vector<std::string> csv_columns() {
  std::vector<std::string> cols(std::begin(kLead), std::end(kLead));
  for (const auto& c : flat_columns()) cols.push_back(c.name);
  return cols;
}

std::string csv_header() {
  std::string out;
  for (const auto& c : csv_columns()) out += (out.empty() ? "" : ",") + c;
  return out + "\n";
}

std::string csv_row(const db::StoredTrial& t) {
  std::string out = std::to_string(t.id) + "," + std::to_string(t.experiment_id) + "," +
                    (t.map_id ? std::to_string(*t.map_id) : "");
  for (const auto& c : flat_columns()) {
    out += ',';
    out += cell(flat_value(t.record, c));
  }
  return out + "\n";
}

}  // namespace mpb::server
