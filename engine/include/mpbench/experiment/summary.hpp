#pragma once
// The paper's Table I (success by map kind) and Table II (performance over successful runs) as
// text. The numbers are aggregated in SQL (db/summary.hpp): the CLI's `summarize`, `demo` and
// the server's summary endpoint share that one implementation.
#include <string>

#include <nlohmann/json.hpp>

namespace mpb {

// Fixed-width text tables for a terminal, from a summary (docs/api.md "Summary").
std::string format_summary_text(const nlohmann::json& summary);

}  // namespace mpb
