#pragma once
// The point-cloud readers behind read_cloud_bytes (private to the map area). Each trusts no
// header: every count is checked against the bytes that follow and against the admission
// limits before anything is allocated, and every size is computed overflow-safe.
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "mpbench/core/limits.hpp"
#include "mpbench/core/result.hpp"

namespace mpb::cloud {

using Points = std::vector<Eigen::Vector3d>;

Result<Points> read_pcd(std::string_view bytes, const AdmissionLimits& limits);
Result<Points> read_ply(std::string_view bytes, const AdmissionLimits& limits);
Result<Points> read_xyz(std::string_view bytes, const AdmissionLimits& limits);

// "<format>: <message>" with code "parse".
Error format_error(std::string_view format, const std::string& message);

// A coordinate in a text cloud: a decimal number (parse_number), or nan/inf in any case, which
// come back as NaN so the point is dropped (scanners write "nan" for missing returns).
bool parse_coordinate(std::string_view token, double& out);

// Whitespace-separated tokens of a text body, without copying it.
class Tokens {
 public:
  explicit Tokens(std::string_view text) : text_(text) {}
  // The next token, or an empty view at the end.
  std::string_view next();
  bool at_end();
  size_t remaining_bytes() const { return text_.size() - pos_; }

 private:
  std::string_view text_;
  size_t pos_ = 0;
};

}  // namespace mpb::cloud
