// Holds the controller for one pick or release and frees it however the scope ends (a
// pick that throws included), so a failed pick never leaves the controller "busy".
#pragma once
#include <atomic>

namespace ur5sc {

class BusyGuard {
 public:
  explicit BusyGuard(std::atomic<bool>& busy) : busy_(busy) {
    bool expected = false;
    owns_ = busy_.compare_exchange_strong(expected, true);
  }
  ~BusyGuard() {
    if (owns_) busy_ = false;
  }
  BusyGuard(const BusyGuard&) = delete;
  BusyGuard& operator=(const BusyGuard&) = delete;
  bool owns() const { return owns_; }

 private:
  std::atomic<bool>& busy_;
  bool owns_ = false;
};

}  // namespace ur5sc
