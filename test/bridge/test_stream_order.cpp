#include <gtest/gtest.h>

#include <cstdint>
#include <limits>

#include "passive_force_control/bridge/stream_order.h"

using passive_force_control::bridge::OrderVerdict;
using passive_force_control::bridge::StreamOrder;

namespace {
double stampOf(int64_t step) {
  return 0.01 * static_cast<double>(step);
}
}  // namespace

TEST(StreamOrder, InOrderAndSmallGapsAreAccepted) {
  StreamOrder o(100, 1.0);
  EXPECT_EQ(o.check(0, 0.0), OrderVerdict::kAccept);
  EXPECT_EQ(o.check(1, stampOf(1)), OrderVerdict::kAccept);
  EXPECT_EQ(o.check(5, stampOf(5)), OrderVerdict::kAccept);  // lost messages: still the newest
  EXPECT_EQ(o.lastStep(), 5);
}

TEST(StreamOrder, ResentStepIsRecognized) {
  StreamOrder o(100, 1.0);
  o.check(0, 0.0);
  EXPECT_EQ(o.check(0, 0.0), OrderVerdict::kResent);
  EXPECT_EQ(o.check(1, 0.01), OrderVerdict::kAccept);
}

TEST(StreamOrder, BackwardsStepOrStampIsRejected) {
  StreamOrder o(100, 1.0);
  o.check(10, stampOf(10));
  EXPECT_EQ(o.check(9, stampOf(9)), OrderVerdict::kReject);
  EXPECT_EQ(o.check(11, stampOf(9)), OrderVerdict::kReject);   // step ahead, stamp backwards
  EXPECT_EQ(o.check(10, stampOf(11)), OrderVerdict::kReject);  // same step, other stamp
  EXPECT_EQ(o.lastStep(), 10);
}

TEST(StreamOrder, OneBogusFuturePacketDoesNotPoisonTheStream) {
  StreamOrder o(100, 1.0);
  for (int64_t k = 0; k < 10; ++k) o.check(k, stampOf(k));
  EXPECT_EQ(o.check(1000000000, stampOf(10)), OrderVerdict::kReject);  // step jump
  EXPECT_EQ(o.check(10, 1e6), OrderVerdict::kReject);                  // stamp jump
  EXPECT_EQ(o.check(std::numeric_limits<int64_t>::max(), stampOf(10)), OrderVerdict::kReject);
  for (int64_t k = 10; k < 20; ++k) {
    EXPECT_EQ(o.check(k, stampOf(k)), OrderVerdict::kAccept) << k;
  }
}

TEST(StreamOrder, RestartedSenderIsResynchronized) {
  StreamOrder o(100, 1.0, 5);
  for (int64_t k = 500; k < 510; ++k) o.check(k, stampOf(k));
  // The world restarted from 0: four rejections, then the fifth consistent message resyncs.
  for (int64_t k = 0; k < 4; ++k) {
    EXPECT_EQ(o.check(k, stampOf(k)), OrderVerdict::kReject) << k;
  }
  EXPECT_EQ(o.check(4, stampOf(4)), OrderVerdict::kResync);
  EXPECT_EQ(o.check(5, stampOf(5)), OrderVerdict::kAccept);
  // Scattered stray packets never resync.
  StreamOrder p(100, 1.0, 3);
  for (int64_t k = 500; k < 510; ++k) p.check(k, stampOf(k));
  EXPECT_EQ(p.check(3, stampOf(3)), OrderVerdict::kReject);
  EXPECT_EQ(p.check(200, stampOf(200)), OrderVerdict::kReject);
  EXPECT_EQ(p.check(7, stampOf(7)), OrderVerdict::kReject);
  EXPECT_EQ(p.lastStep(), 509);
}
