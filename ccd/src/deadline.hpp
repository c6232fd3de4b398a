#pragma once
// A query's time budget (CcdOptions::max_seconds, RobotCcdOptions::max_seconds): whether the
// steady clock has passed start + budget. An infinite budget never reads the clock.
#include <chrono>
#include <cmath>

namespace cdist::ccd::detail {

class Deadline {
 public:
  using Clock = std::chrono::steady_clock;
  Deadline(Clock::time_point start, double seconds) : start_(start), seconds_(seconds), limited_(std::isfinite(seconds)) {}
  bool passed() const {
    return limited_ && std::chrono::duration<double>(Clock::now() - start_).count() > seconds_;
  }

 private:
  Clock::time_point start_;
  double seconds_;
  bool limited_;
};

}  // namespace cdist::ccd::detail
