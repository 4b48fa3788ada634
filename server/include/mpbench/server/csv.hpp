#pragma once
// results.csv: one row per trial; header = the Trial's scalar keys (docs/api.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mpb::server {

std::vector<std::string> csv_columns();
std::string csv_header();
// One CSV row (RFC 4180 quoting) of an API Trial object, newline-terminated.
std::string csv_row(const nlohmann::json& trial);

}  // namespace mpb::server
