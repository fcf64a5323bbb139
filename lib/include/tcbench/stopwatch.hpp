#pragma once
/// \file stopwatch.hpp
/// Wall-clock and thread-CPU time of a code region.

#include <chrono>

namespace tcbench {

/// CPU time consumed by the calling thread, in seconds.
double thread_cpu_seconds();

class Stopwatch {
 public:
  Stopwatch() : wall0_(std::chrono::steady_clock::now()), cpu0_(thread_cpu_seconds()) {}
  [[nodiscard]] double wall_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0_).count();
  }
  [[nodiscard]] double cpu_s() const { return thread_cpu_seconds() - cpu0_; }

 private:
  std::chrono::steady_clock::time_point wall0_;
  double cpu0_;
};

}  // namespace tcbench
