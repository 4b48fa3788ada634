#pragma once
// The admission limits as command-line flags (--max-grid-cells N, ...), one line per limit, so
// `mpbench serve` and its docs list the same set (docs/maps.md, "Admission limits").
#include "cli/args.hpp"
#include "mpbench/core/limits.hpp"

namespace mpb::cli {

// Reads every --max-* flag present over `defaults`; a bad value is a UsageError naming the flag.
AdmissionLimits admission_limit_flags(Args& args, AdmissionLimits defaults);

}  // namespace mpb::cli
