#include "mpbench/experiment/paper_comparison.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "mpbench/experiment/paper_reference.hpp"

namespace mpb {
namespace {

TEST(Wilson, KnownIntervals) {
  // z = 1.96: 0 of 10 -> [0, z^2 / (n + z^2)]; 5 of 10 -> 0.5 -+ 0.2634 (symmetric at p = 1/2).
  const auto none = wilson_interval(0, 10);
  EXPECT_DOUBLE_EQ(none.lower, 0);
  EXPECT_NEAR(none.upper, 3.8416 / 13.8416, 1e-12);
  const auto all = wilson_interval(10, 10);
  EXPECT_NEAR(all.lower, 10 / 13.8416, 1e-12);
  EXPECT_DOUBLE_EQ(all.upper, 1);
  const auto half = wilson_interval(5, 10);
  EXPECT_NEAR(half.lower, 0.2365896, 1e-7);
  EXPECT_NEAR(half.upper, 0.7634104, 1e-7);
  const auto nothing = wilson_interval(0, 0);
  EXPECT_EQ(nothing.lower, 0);
  EXPECT_EQ(nothing.upper, 1);
}

nlohmann::json summary_with(double fe, double gcopter, double altro, int runs) {
  nlohmann::json row = {
      {"map_kind", "maze"}, {"frontend", "jps"}, {"runs", runs}, {"frontend_success", fe}};
  row["total_success"] = {{"gcopter", gcopter}, {"altro", altro}};
  nlohmann::json gc = {{"runs", 7},
                       {"total_ms", 100.0},
                       {"duration_s", 9.0},
                       {"jerk_integral", 4.0},
                       {"tracking_error_m", 0.021},
                       {"rotor_cubed_integral", 7.5e10},
                       {"rpm3_mean", 0.75e10}};  // the per-second mean: not the paper's column
  nlohmann::json perf = {{"frontend", "jps"}, {"frontend_ms", 12.5}};
  perf["backends"] = {{"gcopter", gc}};
  nlohmann::json summary = nlohmann::json::object();
  summary["success"] = nlohmann::json::array({row});
  summary["performance"] = nlohmann::json::array({perf});
  return summary;
}

TEST(PaperComparison, MarksCellsWhoseIntervalMissesThePaper) {
  // Maze JPS in the paper: 100.0 / 87.1 / 75.2.
  const PaperComparison c = compare_with_paper(summary_with(1.0, 0.5, 0.9, 600));
  const SuccessComparisonRow* maze_jps = nullptr;
  for (const auto& row : c.success)
    if (row.map_kind == "maze" && row.frontend == "jps") maze_jps = &row;
  ASSERT_NE(maze_jps, nullptr);
  ASSERT_EQ(maze_jps->cells.size(), 3u);
  EXPECT_EQ(maze_jps->cells[0].mark, PaperMark::consistent);  // 600/600: upper end is 1
  EXPECT_EQ(maze_jps->cells[0].successes, 600);
  EXPECT_EQ(maze_jps->cells[1].mark, PaperMark::below);  // 300/600 vs 0.871
  EXPECT_EQ(maze_jps->cells[1].successes, 300);
  EXPECT_LT(maze_jps->cells[1].interval.upper, 0.871);
  EXPECT_EQ(maze_jps->cells[2].mark, PaperMark::above);  // 540/600 vs 0.752
  // The same rates on 10 runs are too few to tell: consistent.
  const PaperComparison small = compare_with_paper(summary_with(1.0, 0.7, 0.9, 10));
  for (const auto& row : small.success) {
    if (row.map_kind != "maze" || row.frontend != "jps") continue;
    for (const auto& cell : row.cells) EXPECT_EQ(cell.mark, PaperMark::consistent);
  }
  // Every other paper cell has no data; the counts cover all 45 cells.
  EXPECT_EQ(c.below + c.consistent + c.above + c.no_data, 45);
  EXPECT_EQ(c.no_data, 42);
}

TEST(PaperComparison, TableTwoConvertsUnits) {
  const PaperComparison c = compare_with_paper(summary_with(1, 1, 1, 10));
  const auto& jps = c.performance.front();
  ASSERT_EQ(jps.frontend, "jps");
  ASSERT_EQ(jps.metrics.size(), 11u);
  EXPECT_EQ(jps.metrics[0].metric, "frontend_ms");
  EXPECT_DOUBLE_EQ(*jps.metrics[0].ours, 12.5);
  EXPECT_DOUBLE_EQ(jps.metrics[0].paper, 77);
  for (const auto& m : jps.metrics) {
    if (m.backend == "gcopter" && m.metric == "tracking_cm") {
      EXPECT_NEAR(*m.ours, 2.1, 1e-12);
    }
    if (m.backend == "gcopter" && m.metric == "rpm3_1e10") {
      EXPECT_NEAR(*m.ours, 7.5, 1e-12);
    }
    if (m.backend == "gcopter") {
      EXPECT_EQ(m.runs, 7);
    }
    if (m.backend == "altro") {
      EXPECT_FALSE(m.ours.has_value());
    }
  }
  const std::string md = to_markdown(c);
  EXPECT_NE(md.find("| maze | jps | 100.0 [72.2, 100.0] | 100.0"), std::string::npos) << md;
  EXPECT_NE(md.find(paper_reference().citation), std::string::npos);
  const nlohmann::json j = to_json(c);
  EXPECT_EQ(j["success"].size(), 15u);
  EXPECT_EQ(j["marks"]["no_data"], 42);
}

// The transcription against the paper's LaTeX source, when the shared folder is beside the
// checkout (it is for developers and CI).
TEST(PaperReference, MatchesThePapersTableOne) {
  const std::string path = std::string(MPBENCH_SOURCE_DIR) + "/../shared/paper.tex";
  std::ifstream in(path);
  if (!in) GTEST_SKIP() << "paper.tex is not beside the checkout";
  std::stringstream text;
  text << in.rdbuf();
  const std::string tex = text.str();
  const std::map<std::string, std::string> names = {{"jps", "JPS"},
                                                    {"rrtstar", "RRT\\*"},
                                                    {"mpl", "MPL"},
                                                    {"sst", "SST"},
                                                    {"dispersion", "Dispersion"}};
  const std::map<std::string, std::string> kinds = {
      {"real", "Real"}, {"maze", "Maze"}, {"obstacle", "Obstacle"}};
  const size_t table = tex.find("tab: detailed_success_rate");
  ASSERT_NE(table, std::string::npos);
  for (const auto& row : paper_reference().success) {
    // The block of the map kind, then the row of the front-end within it.
    const size_t block = tex.find("{" + kinds.at(row.map_kind) + "}", table);
    ASSERT_NE(block, std::string::npos) << row.map_kind;
    const std::regex line(
        names.at(row.frontend) +
        R"(\s*&\s*([0-9.]+)\\%\s*&\s*(?:\\textbf\{)?([0-9.]+)\\%\}?\s*&\s*(?:\\textbf\{)?([0-9.]+)\\%)");
    std::smatch m;
    const std::string rest = tex.substr(block, 2000);
    ASSERT_TRUE(std::regex_search(rest, m, line)) << row.map_kind << " " << row.frontend;
    EXPECT_NEAR(std::stod(m[1]) / 100, row.frontend_success, 1e-9) << row.frontend;
    EXPECT_NEAR(std::stod(m[2]) / 100, row.gcopter, 1e-9) << row.frontend;
    EXPECT_NEAR(std::stod(m[3]) / 100, row.altro, 1e-9) << row.frontend;
  }
}

}  // namespace
}  // namespace mpb
