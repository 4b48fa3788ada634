#include "cli/limit_flags.hpp"

#include "mpbench/core/limit_fields.hpp"
#include "mpbench/core/number_list.hpp"

namespace mpb::cli {

AdmissionLimits admission_limit_flags(Args& args, AdmissionLimits limits) {
  for (const auto& flag : admission_limit_fields()) {
    const auto text = args.option(flag.flag);
    if (!text) continue;
    const std::string name = std::string("--") + flag.flag;
    if (const auto* integer = std::get_if<uint64_t AdmissionLimits::*>(&flag.member)) {
      const auto v = parse_unsigned(*text, UINT64_MAX);
      if (!v || *v < 1) throw UsageError(name + " must be a positive integer, got '" + *text + "'");
      limits.*(*integer) = *v;
    } else {
      const auto v = parse_number(*text);
      if (!v || !(*v > 0))
        throw UsageError(name + " must be a positive number, got '" + *text + "'");
      limits.*std::get<double AdmissionLimits::*>(flag.member) = *v;
    }
  }
  if (auto bad = limits.invalid()) throw UsageError("admission limits: " + *bad);
  return limits;
}

}  // namespace mpb::cli
