// SPDX-License-Identifier: MIT
// A wall-clock timer for what a run does every so many seconds: flushes and progress lines.
#pragma once
#include <chrono>

namespace bpm {

/// Due at most once every `period` seconds of wall time, never for a period of 0.
class Every {
 public:
  using clock = std::chrono::steady_clock;
  explicit Every(double period) : period_(period), last_(clock::now()) {}
  /// True when `period` has passed since it last was (or since construction). A loop that keeps several
  /// timers reads the clock once and passes `now` to each.
  bool due(clock::time_point now = clock::now()) {
    if (period_ <= 0.0 || std::chrono::duration<double>(now - last_).count() < period_) return false;
    last_ = now;
    return true;
  }

 private:
  double period_;
  clock::time_point last_;
};

}  // namespace bpm
