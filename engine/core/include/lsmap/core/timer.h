#pragma once
/// @file timer.h
/// Wall-clock timing for per-phase reports.

#include <chrono>

namespace lsmap {

/// A monotonic wall-clock stopwatch, started on construction.
class Timer {
 public:
  Timer() : start_(Clock::now()) {}
  /// Restarts the stopwatch.
  void reset() { start_ = Clock::now(); }
  /// Seconds since construction or the last reset().
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

/// Adds the lifetime of the guard to an accumulator (seconds).
class ScopedTimer {
 public:
  explicit ScopedTimer(double& accumulator) : acc_(accumulator) {}
  ~ScopedTimer() { acc_ += timer_.seconds(); }
  ScopedTimer(const ScopedTimer&) = delete;
  ScopedTimer& operator=(const ScopedTimer&) = delete;

 private:
  double& acc_;
  Timer timer_;
};

}  // namespace lsmap
