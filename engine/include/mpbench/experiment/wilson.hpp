#pragma once
// The Wilson score interval of a binomial proportion (Wilson 1927): s successes in n trials at
// z = 1.96 (95 %). Unlike the normal approximation it stays inside [0, 1] and is not empty at
// 0 or n successes, which matters for rates near 0 % or 100 % (JPS, MPL on mazes).
#include <cstdint>

namespace mpb {

struct WilsonInterval {
  double lower = 0, upper = 1;
};

// n = 0 gives [0, 1]: nothing is known.
WilsonInterval wilson_interval(int64_t successes, int64_t trials, double z = 1.96);

}  // namespace mpb
