#pragma once
// A small, strict argument reader: every flag a command reads is consumed, and anything left
// over is an error ("unknown option --budjet-ms"), so typos never pass silently.
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace mpb::cli {

// Thrown for bad command lines; main() prints the message and exits with status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class Args {
 public:
  explicit Args(std::vector<std::string> tokens) : tokens_(std::move(tokens)) {}

  // --name value (or --name=value); nullopt when absent.
  std::optional<std::string> option(const std::string& name);
  std::string option_or(const std::string& name, const std::string& fallback);
  std::string required(const std::string& name);
  // Every occurrence of a repeatable option (--param k=v --param k2=v2).
  std::vector<std::string> options(const std::string& name);
  // --name with no value.
  bool flag(const std::string& name);
  double number(const std::string& name, double fallback);
  std::optional<double> number(const std::string& name);
  long long integer(const std::string& name, long long fallback);
  // "x,y,z" (or more components, e.g. a crop box "x0,y0,z0,x1,y1,z1").
  std::vector<double> numbers(const std::string& name, size_t count);
  std::optional<Eigen::Vector3d> vec3(const std::string& name);
  Eigen::Vector3d required_vec3(const std::string& name);
  // A non-negative integer seed (--seed S).
  uint64_t seed(const std::string& name, uint64_t fallback);
  // Every --name key=value as a JSON object: numbers where the value parses as one, strings
  // otherwise (the names of choice parameters); the receiver validates keys and ranges.
  nlohmann::json key_values(const std::string& name);

  // The next positional argument (not starting with --).
  std::optional<std::string> positional();
  std::string required_positional(const std::string& what);

  // Call when a command has read everything it knows; throws on leftovers.
  void finish() const;

 private:
  std::vector<std::string> tokens_;
};

std::vector<double> parse_numbers(const std::string& text, const std::string& what);

}  // namespace mpb::cli
