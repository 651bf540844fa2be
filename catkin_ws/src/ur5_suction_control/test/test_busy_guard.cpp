// The controller's busy flag: one pick at a time, and free again however a pick ends,
// a pick that throws included.
#include <gtest/gtest.h>
#include <stdexcept>
#include "ur5_suction_control/busy_guard.h"

using ur5sc::BusyGuard;

TEST(BusyGuard, OnePickAtATime) {
  std::atomic<bool> busy{false};
  {
    BusyGuard first(busy);
    ASSERT_TRUE(first.owns());
    EXPECT_TRUE(busy);
    BusyGuard second(busy);
    EXPECT_FALSE(second.owns());  // a second pick while the first runs is refused
    EXPECT_TRUE(busy);
  }
  EXPECT_FALSE(busy);
}

TEST(BusyGuard, ARefusedGuardDoesNotFreeTheRunningPick) {
  std::atomic<bool> busy{false};
  BusyGuard first(busy);
  { BusyGuard refused(busy); }
  EXPECT_TRUE(busy);
}

TEST(BusyGuard, APickThatThrowsFreesTheController) {
  std::atomic<bool> busy{false};
  auto pick = [&busy]() {
    BusyGuard guard(busy);
    if (!guard.owns()) return false;
    throw std::runtime_error("the pick threw");
  };
  EXPECT_THROW(pick(), std::runtime_error);
  EXPECT_FALSE(busy);
  BusyGuard next(busy);
  EXPECT_TRUE(next.owns());
}
