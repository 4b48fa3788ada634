#include "mpbench/core/limit_fields.hpp"

#include <cstdio>

namespace mpb {

std::span<const AdmissionLimitField> admission_limit_fields() {
  using L = AdmissionLimits;
  static const AdmissionLimitField fields[] = {
      {"max-grid-cells", &L::max_grid_cells,
       "cells of any one grid a map implies (planning, inflated, ECS, distance transform)"},
      {"max-cloud-points", &L::max_cloud_points,
       "points of one cloud (or leaves of one octree), claimed or read"},
      {"max-file-bytes", &L::max_file_bytes, "bytes of one file read whole"},
      {"max-maps", &L::max_maps, "maps per experiment"},
      {"max-trials", &L::max_trials, "trials per experiment"},
      {"max-problems-per-map", &L::max_problems_per_map, "problems per map"},
      {"max-budget-ms", &L::max_budget_ms, "front-end wall-clock budget per plan"},
      {"max-budget-iters", &L::max_budget_iters, "front-end iterations per plan"},
      {"max-inflation-cells", &L::max_inflation_cells,
       "inflation radius over the planning resolution"},
      {"min-resolution", &L::min_resolution, "smallest grid resolution (m)"},
      {"max-resolution", &L::max_resolution, "largest grid resolution (m)"},
  };
  return fields;
}

std::vector<std::string> admission_limit_args(const AdmissionLimits& limits) {
  std::vector<std::string> args;
  for (const auto& f : admission_limit_fields()) {
    args.push_back(std::string("--") + f.flag);
    if (const auto* integer = std::get_if<uint64_t AdmissionLimits::*>(&f.member)) {
      args.push_back(std::to_string(limits.*(*integer)));
    } else {
      char buf[32];  // %.17g: the double exactly, in the strict number grammar
      std::snprintf(buf, sizeof buf, "%.17g",
                    limits.*std::get<double AdmissionLimits::*>(f.member));
      args.push_back(buf);
    }
  }
  return args;
}

}  // namespace mpb
