// libFuzzer harness: scripts/fuzz.sh las (fuzz/fuzz_targets.hpp says what it checks).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mpb::fuzz::las({reinterpret_cast<const char*>(data), size});
  return 0;
}
