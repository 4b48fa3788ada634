#pragma once
// Every admission limit by name, in one list: `mpbench serve --max-grid-cells N ...` reads them,
// the server hands its own to each task worker process as the same flags, and docs/maps.md
// ("Admission limits") lists them.
#include <cstdint>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "mpbench/core/limits.hpp"

namespace mpb {

struct AdmissionLimitField {
  const char* flag;  // "max-grid-cells": the flag without its "--"
  std::variant<uint64_t AdmissionLimits::*, double AdmissionLimits::*> member;
  const char* help;
};
std::span<const AdmissionLimitField> admission_limit_fields();

// {"--max-grid-cells", "50000000", ...}: every limit as flags, values exact (doubles round trip).
std::vector<std::string> admission_limit_args(const AdmissionLimits& limits);

}  // namespace mpb
