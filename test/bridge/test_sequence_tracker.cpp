#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "passive_force_control/bridge/sequence_tracker.h"

using passive_force_control::bridge::SequenceResult;
using passive_force_control::bridge::SequenceTracker;

TEST(SequenceTracker, InOrderStreamHasNoGaps) {
  SequenceTracker t;
  EXPECT_EQ(t.observe(10), SequenceResult::kFirst);
  for (int64_t s = 11; s < 100; ++s) {
    EXPECT_EQ(t.observe(s), SequenceResult::kInOrder);
  }
  EXPECT_EQ(t.gaps(), 0u);
  EXPECT_EQ(t.missedTotal(), 0u);
}

TEST(SequenceTracker, GapsCountTheLostMessages) {
  SequenceTracker t;
  t.observe(0);
  EXPECT_EQ(t.observe(4), SequenceResult::kGap);
  EXPECT_EQ(t.lastMissed(), 3);
  EXPECT_EQ(t.observe(5), SequenceResult::kInOrder);
  EXPECT_EQ(t.observe(7), SequenceResult::kGap);
  EXPECT_EQ(t.gaps(), 2u);
  EXPECT_EQ(t.missedTotal(), 4u);
}

TEST(SequenceTracker, RepeatedAndReorderedAreFlagged) {
  SequenceTracker t;
  t.observe(0);
  t.observe(1);
  t.observe(2);
  EXPECT_EQ(t.observe(2), SequenceResult::kRepeated);
  EXPECT_EQ(t.observe(1), SequenceResult::kRepeated);
  EXPECT_EQ(t.repeated(), 2u);
  EXPECT_EQ(t.last(), 2);
  EXPECT_EQ(t.observe(3), SequenceResult::kInOrder);
}

TEST(SequenceTracker, RestartedSenderIsAcceptedStrayPacketsAreNot) {
  SequenceTracker t(3);
  for (int64_t s = 100; s < 110; ++s) {
    t.observe(s);
  }
  // Stray old packets, not consecutive: never a restart.
  EXPECT_EQ(t.observe(5), SequenceResult::kRepeated);
  EXPECT_EQ(t.observe(50), SequenceResult::kRepeated);
  EXPECT_EQ(t.observe(110), SequenceResult::kInOrder);
  // A sender that started again from 0.
  EXPECT_EQ(t.observe(0), SequenceResult::kRepeated);
  EXPECT_EQ(t.observe(1), SequenceResult::kRepeated);
  EXPECT_EQ(t.observe(2), SequenceResult::kRestarted);
  EXPECT_EQ(t.observe(3), SequenceResult::kInOrder);
  EXPECT_EQ(t.restarts(), 1u);
}

TEST(SequenceTracker, HugeJumpDoesNotOverflow) {
  SequenceTracker t;
  t.observe(std::numeric_limits<int64_t>::min());
  EXPECT_EQ(t.observe(std::numeric_limits<int64_t>::max()), SequenceResult::kGap);
  EXPECT_EQ(t.lastMissed(), std::numeric_limits<int64_t>::max());
}
