#pragma once
// The paper's Table I (success by map kind) and Table II (performance over successful runs),
// computed from result lines. The CLI's `summarize` and the server's summary endpoint share it.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace mpb {

// Shape of docs/api.md "Summary" (without experiment_id): {"trials", "success": [...],
// "performance": [...], "failures": [...]}. Rows follow the order in which front-ends, back-ends
// and map kinds first appear in `lines`.
nlohmann::json summarize_lines(const std::vector<nlohmann::json>& lines);

// Fixed-width text tables for a terminal.
std::string format_summary_text(const nlohmann::json& summary);

}  // namespace mpb
