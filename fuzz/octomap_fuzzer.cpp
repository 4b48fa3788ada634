// libFuzzer harness: scripts/fuzz.sh octomap (fuzz/fuzz_targets.hpp says what it checks).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mpb::fuzz::octomap({reinterpret_cast<const char*>(data), size});
  return 0;
}
