#pragma once
// The paper's published results as reference data, transcribed from the paper's LaTeX source
// (shared/paper.tex beside the checkout):
//   Y. S. Shao, Y. Wu, L. Jarin-Lipschitz, P. Chaudhari, V. Kumar, "Design and Evaluation of
//   Motion Planners for Quadrotors in Environments with Varying Complexities",
//   Table I ("Planning Success Rate on Different Maps": 600 maps per kind) and Table II
//   ("Performance of Planners for Successful Runs", over all maps).
// Planner and map names are mpbench's (RRT* -> rrtstar); rates are fractions, not percent.
#include <string>
#include <vector>

namespace mpb {

struct PaperSuccessRow {
  std::string map_kind;  // real, maze, obstacle
  std::string frontend;  // jps, rrtstar, mpl, sst, dispersion
  double frontend_success;
  double gcopter;  // total success with each back-end
  double altro;
};

struct PaperBackendPerformance {
  double total_ms;     // front-end + back-end computation
  double duration_s;   // trajectory time
  double jerk;         // average trajectory jerk squared, m^2/s^5
  double tracking_cm;  // average tracking error
  double rpm3_1e10;    // average RPM^3 / 1e10
};

struct PaperPerformanceRow {
  std::string frontend;
  double frontend_ms;
  PaperBackendPerformance gcopter, altro;
};

struct PaperReference {
  std::string citation;
  int maps_per_kind = 600;
  std::vector<PaperSuccessRow> success;          // Table I, in the paper's row order
  std::vector<PaperPerformanceRow> performance;  // Table II
};

const PaperReference& paper_reference();

}  // namespace mpb
