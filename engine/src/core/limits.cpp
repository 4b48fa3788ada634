#include "mpbench/core/limits.hpp"

#include <climits>
#include <cmath>
#include <cstdio>
#include <limits>

namespace mpb {
namespace {

// Integers as integers (exactly, up to 1e15), anything else in 4 significant digits.
std::string format_value(double v) {
  char buf[64];
  if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 1e15)
    std::snprintf(buf, sizeof buf, "%.0f", v);
  else
    std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string dims_text(const Eigen::Vector3i& d) {
  return std::to_string(d.x()) + " x " + std::to_string(d.y()) + " x " + std::to_string(d.z());
}

// A double cannot tell cell centres apart beyond |x| / resolution = 2^52; 2^32 keeps each centre
// within 2^-20 cells of where it belongs.
constexpr double kMaxCoordinateCells = 4294967296.0;

}  // namespace

std::optional<std::string> AdmissionLimits::invalid() const {
  if (max_grid_cells < 1) return "max_grid_cells must be at least 1";
  if (max_cloud_points < 1) return "max_cloud_points must be at least 1";
  if (max_file_bytes < 1) return "max_file_bytes must be at least 1";
  if (max_maps < 1 || max_maps > INT_MAX) return "max_maps must be in [1, 2^31 - 1]";
  if (max_trials < 1) return "max_trials must be at least 1";
  if (max_problems_per_map < 1 || max_problems_per_map > INT_MAX)
    return "max_problems_per_map must be in [1, 2^31 - 1]";
  if (!(max_budget_ms >= 1) || !std::isfinite(max_budget_ms))
    return "max_budget_ms must be a finite number >= 1";
  if (max_budget_iters < 1) return "max_budget_iters must be at least 1";
  if (!(max_inflation_cells > 0) || !std::isfinite(max_inflation_cells))
    return "max_inflation_cells must be positive and finite";
  if (!(min_resolution > 0) || !std::isfinite(max_resolution) || min_resolution > max_resolution)
    return "resolutions must satisfy 0 < min_resolution <= max_resolution < inf";
  return std::nullopt;
}

Error limit_error(std::string_view what, std::string_view limit, double value, double max) {
  return {kLimitExceeded, std::string(what) + ": " + format_value(value) + " exceeds " +
                              std::string(limit) + " = " + format_value(max)};
}

std::optional<uint64_t> checked_mul(uint64_t a, uint64_t b) {
  uint64_t out = 0;
  if (__builtin_mul_overflow(a, b, &out)) return std::nullopt;
  return out;
}

std::optional<uint64_t> checked_add(uint64_t a, uint64_t b) {
  uint64_t out = 0;
  if (__builtin_add_overflow(a, b, &out)) return std::nullopt;
  return out;
}

uint64_t saturating_mul(uint64_t a, uint64_t b) {
  return checked_mul(a, b).value_or(std::numeric_limits<uint64_t>::max());
}

Status admit_count(std::string_view what, std::string_view limit, uint64_t value, uint64_t max) {
  if (value <= max) return Ok{};
  return limit_error(what, limit, static_cast<double>(value), static_cast<double>(max));
}

Result<Eigen::Vector3i> grid_dims(const Eigen::Vector3d& size, double resolution) {
  if (!(resolution > 0) || !std::isfinite(resolution))
    return invalid_argument("grid resolution must be positive and finite, got " +
                            format_value(resolution));
  if (!size.allFinite() || (size.array() < 0).any())
    return invalid_argument("grid box must have finite, non-negative extents");
  Eigen::Vector3i dims;
  for (int a = 0; a < 3; ++a) {
    const double n = std::ceil(size[a] / resolution - 1e-9);
    if (!(n <= INT_MAX))
      return Error{kLimitExceeded, "grid axis of " + format_value(size[a]) + " m at " +
                                       format_value(resolution) + " m needs " + format_value(n) +
                                       " cells, more than a grid axis holds (2^31 - 1)"};
    dims[a] = n < 1 ? 1 : static_cast<int>(n);
  }
  return dims;
}

uint64_t grid_cells(const Eigen::Vector3i& dims) {
  if ((dims.array() < 0).any()) return 0;
  return saturating_mul(
      saturating_mul(static_cast<uint64_t>(dims.x()), static_cast<uint64_t>(dims.y())),
      static_cast<uint64_t>(dims.z()));
}

Status admit_grid(std::string_view what, const Eigen::Vector3d& origin, const Eigen::Vector3i& dims,
                  double resolution, const AdmissionLimits& limits) {
  const std::string where(what);
  if (!std::isfinite(resolution) || resolution < limits.min_resolution)
    return Error{kLimitExceeded,
                 where + ": resolution " + format_value(resolution) +
                     " m is below min_resolution = " + format_value(limits.min_resolution) + " m"};
  if (resolution > limits.max_resolution)
    return limit_error(where + ": resolution (m)", "max_resolution", resolution,
                       limits.max_resolution);
  if ((dims.array() < 1).any()) return invalid_argument(where + ": grid dims must be positive");
  const uint64_t cells = grid_cells(dims);
  if (cells > limits.max_grid_cells)
    return Error{kLimitExceeded, where + ": " + dims_text(dims) + " = " +
                                     format_value(double(dims.x()) * dims.y() * dims.z()) +
                                     " cells exceeds max_grid_cells = " +
                                     format_value(static_cast<double>(limits.max_grid_cells))};
  if (!origin.allFinite()) return invalid_argument(where + ": origin must be finite");
  for (int a = 0; a < 3; ++a) {
    const double far = (std::fabs(origin[a]) + dims[a] * resolution) / resolution;
    if (far > kMaxCoordinateCells)
      return Error{kLimitExceeded,
                   where + ": coordinates up to " + format_value(far * resolution) + " m at " +
                       format_value(resolution) +
                       " m are too far from 0 for cells to be told apart (at most 2^32 cells)"};
  }
  return Ok{};
}

Status admit_box(std::string_view what, const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                 double resolution, const AdmissionLimits& limits) {
  auto dims = grid_dims(size, resolution);
  if (!dims) return Error{dims.error().code, std::string(what) + ": " + dims.error().message};
  return admit_grid(what, origin, *dims, resolution, limits);
}

Status admit_map(std::string_view what, const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                 const MapGrids& grids, const AdmissionLimits& limits) {
  const std::string where(what);
  if (auto s = admit_box(where + ": planning grid at " + format_value(grids.resolution) + " m",
                         origin, size, grids.resolution, limits);
      !s)
    return s;
  if (auto s = admit_box(
          where + ": ECS grid at the robot radius " + format_value(grids.ecs_radius) + " m", origin,
          size, grids.ecs_radius, limits);
      !s)
    return s;
  if (!(grids.inflation >= 0) || !std::isfinite(grids.inflation))
    return invalid_argument(where + ": inflation must be finite and non-negative");
  const double reach = grids.inflation / grids.resolution;
  if (reach > limits.max_inflation_cells)
    return limit_error(where + ": inflation " + format_value(grids.inflation) + " m at " +
                           format_value(grids.resolution) + " m, in cells,",
                       "max_inflation_cells", reach, limits.max_inflation_cells);
  return Ok{};
}

}  // namespace mpb
