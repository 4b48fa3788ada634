#pragma once
#include <chrono>

namespace mpb {

// Wall-clock timing for the compute-time metrics (steady clock: immune to clock changes).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  explicit Stopwatch(std::chrono::steady_clock::time_point start) : start_(start) {}
  double elapsed_ms() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }
  void restart() { start_ = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace mpb
