#pragma once
// Admission limits: the most memory and work one request, file or spec may ask for, checked
// before anything is allocated (docs/maps.md, "Admission limits"). One struct, shared by the CLI
// (defaults), the server (filled from `mpbench serve` flags) and the runner (the limits a spec
// was admitted under travel with it). A refusal is an Error with code "limit_exceeded" whose
// message names the limit and the value that broke it.
//
// Every count here is 64-bit and every product is overflow-checked: a header claiming 2^63
// points or a box of 2^21 x 2^21 x 2^22 cells is refused, never wrapped to a small number.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "mpbench/core/result.hpp"

namespace mpb {

inline constexpr const char* kLimitExceeded = "limit_exceeded";

// Seeds are at most 2^53 - 1 everywhere (specs, the CLI, the API), so that a seed survives a
// round trip through JSON numbers and JavaScript.
inline constexpr uint64_t kMaxSeed = (uint64_t{1} << 53) - 1;

struct AdmissionLimits {
  // Cells of any one grid a map implies: the planning grid (and the inflated copy, distance
  // transform and clearance map of the same dims, ~22 bytes per cell together) and the ECS grid
  // at the robot radius (~9 bytes per cell). The paper's 20 x 10 x 5 m map at 0.1 m is 1e6.
  uint64_t max_grid_cells = 50'000'000;
  // Points of one point cloud, as claimed by its header or as read (24 bytes each in memory).
  uint64_t max_cloud_points = 20'000'000;
  // Bytes of one file read whole (a point cloud, an .mpmap); also bounds what a compressed
  // body may claim to expand to.
  uint64_t max_file_bytes = uint64_t{2} << 30;
  uint64_t max_maps = 100'000;                // maps per experiment (sum over its map sets)
  uint64_t max_trials = 5'000'000;            // maps x problems x front-ends x back-ends
  uint64_t max_problems_per_map = 1'000;      // problems sampled per map
  double max_budget_ms = 600'000;             // front-end wall-clock budget per plan
  uint64_t max_budget_iters = 1'000'000'000;  // front-end iteration budget per plan
  // Inflation radius over the planning resolution: the reach of the inflation in cells.
  double max_inflation_cells = 100;
  // Grid resolutions (planning, ECS radius, stored maps) outside this range are refused, and so
  // are coordinates so far from 0 that a double cannot place a cell centre within 2^-20 cells.
  double min_resolution = 1e-3;  // m
  double max_resolution = 1e3;   // m

  // What is wrong with the limits themselves (zero or negative, min above max), or nothing.
  std::optional<std::string> invalid() const;
};

// An Error with code "limit_exceeded": "<what>: <value> exceeds <limit> = <max>".
Error limit_error(std::string_view what, std::string_view limit, double value, double max);

// a * b and a + b, or nothing when the result does not fit in 64 bits.
std::optional<uint64_t> checked_mul(uint64_t a, uint64_t b);
std::optional<uint64_t> checked_add(uint64_t a, uint64_t b);
// a * b, or UINT64_MAX when it overflows (for counts that are compared against a limit).
uint64_t saturating_mul(uint64_t a, uint64_t b);

// `value` <= `max`, or a limit_error naming `limit`.
Status admit_count(std::string_view what, std::string_view limit, uint64_t value, uint64_t max);

// The cells a box of `size` needs at `resolution`: ceil(size / resolution) per axis (at least
// 1; a 1e-9 tolerance keeps 20 m / 0.1 m at 200), the rule VoxelMap::covering allocates by.
// An error, never a wrapped number, when size or resolution is not finite and positive or an
// axis needs more than 2^31 - 1 cells.
Result<Eigen::Vector3i> grid_dims(const Eigen::Vector3d& size, double resolution);
// nx * ny * nz in 64 bits, UINT64_MAX when it overflows (2^21 x 2^21 x 2^22 does); 0 for
// negative dims.
uint64_t grid_cells(const Eigen::Vector3i& dims);

// A grid of `dims` at `resolution` with its box starting at `origin`: resolution within
// [min_resolution, max_resolution], cells within max_grid_cells, coordinates representable.
// `what` names the grid in the message ("planning grid at 0.1 m").
Status admit_grid(std::string_view what, const Eigen::Vector3d& origin, const Eigen::Vector3i& dims,
                  double resolution, const AdmissionLimits& limits);
// The same for a box not yet divided into cells.
Status admit_box(std::string_view what, const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                 double resolution, const AdmissionLimits& limits);

// Every grid one map of an experiment implies, for a box `size` from `origin`: the planning grid
// at `resolution` (also the inflated map, distance transform and clearance map), the ECS grid at
// `ecs_radius`, and the inflation radius in planning cells.
struct MapGrids {
  double resolution = 0.1;  // m, planning grid
  double ecs_radius = 0.2;  // m, the robot radius: the ECS grid
  double inflation = 0.3;   // m
};
Status admit_map(std::string_view what, const Eigen::Vector3d& origin, const Eigen::Vector3d& size,
                 const MapGrids& grids, const AdmissionLimits& limits);

}  // namespace mpb
