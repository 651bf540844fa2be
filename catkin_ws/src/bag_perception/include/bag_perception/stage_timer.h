#pragma once

#include <chrono>
#include <string>

#include "bag_perception/types.h"

namespace bag_perception {

// Appends the milliseconds since the last mark() to a StageTimings list.
class StageTimer {
 public:
  explicit StageTimer(StageTimings* timings) : timings_(timings), last_(Clock::now()) {}

  void mark(const std::string& stage) {
    const auto now = Clock::now();
    if (timings_ != nullptr) {
      timings_->emplace_back(stage, std::chrono::duration<double, std::milli>(now - last_).count());
    }
    last_ = now;
  }

 private:
  using Clock = std::chrono::steady_clock;
  StageTimings* timings_;
  Clock::time_point last_;
};

}  // namespace bag_perception
