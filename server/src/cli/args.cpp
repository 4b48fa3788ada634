#include "cli/args.hpp"

#include <cstdint>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/number_list.hpp"

namespace mpb::cli {

std::optional<std::string> Args::option(const std::string& name) {
  const std::string flag = "--" + name, prefix = flag + "=";
  for (size_t i = 0; i < tokens_.size(); ++i) {
    if (tokens_[i] == flag) {
      if (i + 1 >= tokens_.size()) throw UsageError("option " + flag + " needs a value");
      std::string value = tokens_[i + 1];
      tokens_.erase(tokens_.begin() + i, tokens_.begin() + i + 2);
      return value;
    }
    if (tokens_[i].rfind(prefix, 0) == 0) {
      std::string value = tokens_[i].substr(prefix.size());
      tokens_.erase(tokens_.begin() + i);
      return value;
    }
  }
  return std::nullopt;
}

std::string Args::option_or(const std::string& name, const std::string& fallback) {
  auto v = option(name);
  return v ? *v : fallback;
}

std::string Args::required(const std::string& name) {
  auto v = option(name);
  if (!v) throw UsageError("missing required option --" + name);
  return *v;
}

std::vector<std::string> Args::options(const std::string& name) {
  std::vector<std::string> out;
  while (auto v = option(name)) out.push_back(*v);
  return out;
}

bool Args::flag(const std::string& name) {
  for (size_t i = 0; i < tokens_.size(); ++i)
    if (tokens_[i] == "--" + name) {
      tokens_.erase(tokens_.begin() + i);
      return true;
    }
  return false;
}

std::vector<double> parse_numbers(const std::string& text, const std::string& what) {
  auto numbers = parse_number_list(text);
  if (!numbers)
    throw UsageError(what + ": '" + text + "' is not a comma-separated list of numbers");
  return *numbers;
}

std::optional<double> Args::number(const std::string& name) {
  auto v = option(name);
  if (!v) return std::nullopt;
  auto values = parse_numbers(*v, "--" + name);
  if (values.size() != 1) throw UsageError("--" + name + " takes one number");
  return values[0];
}

double Args::number(const std::string& name, double fallback) {
  auto v = number(name);
  return v ? *v : fallback;
}

long long Args::integer(const std::string& name, long long fallback) {
  auto v = option(name);
  if (!v) return fallback;
  const auto x = parse_integer(*v, INT64_MIN, INT64_MAX);
  if (!x) throw UsageError("--" + name + " must be an integer, got '" + *v + "'");
  return *x;
}

std::vector<double> Args::numbers(const std::string& name, size_t count) {
  auto v = option(name);
  if (!v) return {};
  auto values = parse_numbers(*v, "--" + name);
  if (values.size() != count)
    throw UsageError("--" + name + " takes " + std::to_string(count) + " comma-separated numbers");
  return values;
}

std::optional<Eigen::Vector3d> Args::vec3(const std::string& name) {
  auto v = numbers(name, 3);
  if (v.empty()) return std::nullopt;
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Vector3d Args::required_vec3(const std::string& name) {
  auto v = vec3(name);
  if (!v) throw UsageError("--" + name + " x,y,z is required");
  return *v;
}

uint64_t Args::seed(const std::string& name, uint64_t fallback) {
  auto text = option(name);
  if (!text) return fallback;
  const auto v = parse_unsigned(*text, kMaxSeed);
  if (!v)
    throw UsageError("--" + name + " must be an integer in [0, 2^53 - 1], got '" + *text + "'");
  return *v;
}

nlohmann::json Args::key_values(const std::string& name) {
  nlohmann::json out = nlohmann::json::object();
  for (const std::string& kv : options(name)) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError("--" + name + " takes key=value, got '" + kv + "'");
    const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
    if (const auto number = parse_number(value))
      out[key] = *number;
    else
      out[key] = value;
  }
  return out;
}

std::optional<std::string> Args::positional() {
  for (size_t i = 0; i < tokens_.size(); ++i) {
    if (tokens_[i].rfind("--", 0) == 0) return std::nullopt;  // options come after positionals
    std::string value = tokens_[i];
    tokens_.erase(tokens_.begin() + i);
    return value;
  }
  return std::nullopt;
}

std::string Args::required_positional(const std::string& what) {
  auto v = positional();
  if (!v) throw UsageError("missing " + what);
  return *v;
}

void Args::finish() const {
  if (tokens_.empty()) return;
  std::string rest;
  for (const auto& t : tokens_) rest += (rest.empty() ? "" : " ") + t;
  throw UsageError("unknown or unused arguments: " + rest);
}

}  // namespace mpb::cli
