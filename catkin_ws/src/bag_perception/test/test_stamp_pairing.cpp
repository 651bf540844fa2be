// StampPairer: a box is paired with the cloud of its frame as soon as both are in.
#include <string>

#include <gtest/gtest.h>

#include "bag_perception/stamp_pairing.h"

namespace bp = bag_perception;

namespace {
constexpr int64_t kMs = 1000000;
constexpr int64_t kFrame = 33333333;  // 30 Hz
using Pairer = bp::StampPairer<std::string, int>;
}  // namespace

TEST(StampPairing, PairsOnTheSecondArrivalWithoutWaitingForTheNextFrame) {
  Pairer pairer(15 * kMs, 10);
  EXPECT_FALSE(pairer.addFirst(0, "cloud0"));
  const auto pair = pairer.addSecond(0, 7);  // the box of frame 0, before frame 1 exists
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->first, "cloud0");
  EXPECT_EQ(pair->second, 7);
  EXPECT_EQ(pairer.heldFirsts(), 0u);
  EXPECT_EQ(pairer.heldSeconds(), 0u);
}

TEST(StampPairing, LateBoxFindsItsOwnFrameAmongNewerClouds) {
  Pairer pairer(15 * kMs, 10);
  for (int k = 0; k < 4; ++k) EXPECT_FALSE(pairer.addFirst(k * kFrame, "cloud" + std::to_string(k)));
  // The detector's box of frame 1 arrives after frame 3's cloud, its stamp 2 ms off.
  const auto pair = pairer.addSecond(kFrame + 2 * kMs, 1);
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->first, "cloud1");
  EXPECT_EQ(pairer.heldFirsts(), 2u);  // cloud0 is let go: no box for it can still come
}

TEST(StampPairing, MessagesNoLaterArrivalCanPairAreLetGo) {
  Pairer pairer(15 * kMs, 10);
  // The detector skipped frames 0-2: their clouds are let go once the box of frame 3 is in.
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(pairer.addFirst(k * kFrame, "cloud" + std::to_string(k)));
  ASSERT_TRUE(pairer.addSecond(3 * kFrame, 3));
  EXPECT_EQ(pairer.heldFirsts(), 1u);  // cloud4 only
  // A box whose cloud never came is let go by a newer cloud.
  EXPECT_FALSE(pairer.addSecond(6 * kFrame, 6));
  EXPECT_FALSE(pairer.addFirst(7 * kFrame, "cloud7"));
  EXPECT_EQ(pairer.heldSeconds(), 0u);
  EXPECT_EQ(pairer.heldFirsts(), 1u);  // cloud7; cloud4 is older than box 6 - tolerance
}

TEST(StampPairing, BoxBeforeItsCloudIsHeldUntilTheCloudComes) {
  Pairer pairer(15 * kMs, 10);
  EXPECT_FALSE(pairer.addSecond(5 * kFrame, 5));
  EXPECT_FALSE(pairer.addFirst(4 * kFrame, "cloud4"));  // another frame: no pair
  const auto pair = pairer.addFirst(5 * kFrame - 3 * kMs, "cloud5");
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->first, "cloud5");
  EXPECT_EQ(pair->second, 5);
}

TEST(StampPairing, OutsideTheToleranceNothingPairs) {
  Pairer late(15 * kMs, 10);
  EXPECT_FALSE(late.addFirst(0, "cloud0"));
  EXPECT_FALSE(late.addSecond(16 * kMs, 1));  // 16 ms after the cloud
  Pairer early(15 * kMs, 10);
  EXPECT_FALSE(early.addFirst(16 * kMs, "cloud1"));
  EXPECT_FALSE(early.addSecond(0, 1));  // 16 ms before it
  EXPECT_EQ(early.heldFirsts(), 1u);
  EXPECT_EQ(early.heldSeconds(), 1u);
  Pairer edge(15 * kMs, 10);
  EXPECT_FALSE(edge.addFirst(0, "cloud0"));
  EXPECT_TRUE(edge.addSecond(15 * kMs, 3));  // the tolerance itself is inside
}

TEST(StampPairing, NearestHeldMessageWinsAndIsUsedOnce) {
  Pairer pairer(20 * kMs, 10);
  EXPECT_FALSE(pairer.addFirst(0, "far"));
  EXPECT_FALSE(pairer.addFirst(18 * kMs, "near"));
  const auto pair = pairer.addSecond(12 * kMs, 1);
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->first, "near");
  const auto second = pairer.addSecond(12 * kMs, 2);  // "near" is used up; "far" is 12 ms off
  ASSERT_TRUE(second);
  EXPECT_EQ(second->first, "far");
}

TEST(StampPairing, HoldsAtMostDepthPerStreamOldestLetGo) {
  Pairer pairer(15 * kMs, 3);
  for (int k = 0; k < 5; ++k) EXPECT_FALSE(pairer.addFirst(k * kFrame, "cloud" + std::to_string(k)));
  EXPECT_EQ(pairer.heldFirsts(), 3u);
  EXPECT_FALSE(pairer.addSecond(kFrame, 1));  // frame 1 was let go
  ASSERT_TRUE(pairer.addSecond(2 * kFrame, 2));
}

TEST(StampPairing, BadToleranceOrDepthIsRefused) {
  EXPECT_THROW(Pairer(0, 10), std::invalid_argument);
  EXPECT_THROW(Pairer(-kMs, 10), std::invalid_argument);
  EXPECT_THROW(Pairer(kMs, 0), std::invalid_argument);
}
