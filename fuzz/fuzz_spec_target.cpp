#include <string>

#include "fuzz_targets.hpp"
#include "mpbench/experiment/spec.hpp"

namespace mpb::fuzz {

void spec(std::string_view input) {
  const AdmissionLimits l = limits();
  auto parsed = parse_experiment_spec_text(std::string(input), l);
  if (!parsed) return check_error(parsed.error());
  check(static_cast<uint64_t>(parsed->map_count()) <= l.max_maps, "maps within max_maps");
  check(static_cast<uint64_t>(parsed->trial_count()) <= l.max_trials, "trials within max_trials");
  const auto canonical = parsed->to_json();
  auto again = parse_experiment_spec(canonical, l);
  check(again.ok(), "the canonical form of a spec parses");
  check(again->to_json() == canonical, "the canonical form is a fixed point");
}

}  // namespace mpb::fuzz
