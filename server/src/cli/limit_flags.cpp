#include "cli/limit_flags.hpp"

#include <variant>

#include "mpbench/core/number_list.hpp"

namespace mpb::cli {
namespace {

struct LimitFlag {
  const char* name;
  std::variant<uint64_t AdmissionLimits::*, double AdmissionLimits::*> field;
  const char* help;
};

const LimitFlag kFlags[] = {
    {"max-grid-cells", &AdmissionLimits::max_grid_cells,
     "cells of any one grid a map implies (planning, inflated, ECS, distance transform)"},
    {"max-cloud-points", &AdmissionLimits::max_cloud_points, "points of one uploaded cloud"},
    {"max-file-bytes", &AdmissionLimits::max_file_bytes, "bytes of one file read whole"},
    {"max-maps", &AdmissionLimits::max_maps, "maps per experiment"},
    {"max-trials", &AdmissionLimits::max_trials, "trials per experiment"},
    {"max-problems-per-map", &AdmissionLimits::max_problems_per_map, "problems per map"},
    {"max-budget-ms", &AdmissionLimits::max_budget_ms, "front-end wall-clock budget per plan"},
    {"max-budget-iters", &AdmissionLimits::max_budget_iters, "front-end iterations per plan"},
    {"max-inflation-cells", &AdmissionLimits::max_inflation_cells,
     "inflation radius over the planning resolution"},
    {"min-resolution", &AdmissionLimits::min_resolution, "smallest grid resolution (m)"},
    {"max-resolution", &AdmissionLimits::max_resolution, "largest grid resolution (m)"},
};

}  // namespace

AdmissionLimits admission_limit_flags(Args& args, AdmissionLimits limits) {
  for (const auto& flag : kFlags) {
    const auto text = args.option(flag.name);
    if (!text) continue;
    const std::string name = std::string("--") + flag.name;
    if (auto* integer = std::get_if<uint64_t AdmissionLimits::*>(&flag.field)) {
      const auto v = parse_unsigned(*text, UINT64_MAX);
      if (!v || *v < 1) throw UsageError(name + " must be a positive integer, got '" + *text + "'");
      limits.*(*integer) = *v;
    } else {
      const auto v = parse_number(*text);
      if (!v || !(*v > 0))
        throw UsageError(name + " must be a positive number, got '" + *text + "'");
      limits.*std::get<double AdmissionLimits::*>(flag.field) = *v;
    }
  }
  if (auto bad = limits.invalid()) throw UsageError("admission limits: " + *bad);
  return limits;
}

}  // namespace mpb::cli
