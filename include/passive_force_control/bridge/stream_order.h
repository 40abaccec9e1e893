#pragma once

#include <cstdint>

namespace passive_force_control::bridge {

enum class OrderVerdict {
  kAccept,  // the next message of the stream
  kResent,  // the same step and stamp again (the world re-sends while it waits)
  kReject,  // backwards, or an implausible jump: dropped
  kResync,  // several consecutive messages agree on a new origin (the sender restarted)
};

const char* toString(OrderVerdict verdict);

/// Orders one stream by (step, stamp): each message must advance the step by 1..max_step_jump
/// and the stamp by 0..max_stamp_jump s. One bogus packet with a far-future step or stamp thus
/// cannot poison the stream (everything after it would look old); a sender that really
/// restarted, or a link that came back after a long outage, is accepted again once
/// `resync_after` consecutive messages are in order among themselves.
class StreamOrder {
 public:
  StreamOrder(int64_t max_step_jump, double max_stamp_jump, int resync_after = 5);

  OrderVerdict check(int64_t step, double stamp);

  bool started() const { return started_; }
  int64_t lastStep() const { return last_step_; }
  double lastStamp() const { return last_stamp_; }

 private:
  bool follows(int64_t step, double stamp, int64_t prev_step, double prev_stamp) const;

  int64_t max_step_jump_;
  double max_stamp_jump_;
  int resync_after_;
  bool started_ = false;
  int64_t last_step_ = 0;
  double last_stamp_ = 0.0;
  int run_ = 0;
  int64_t run_step_ = 0;
  double run_stamp_ = 0.0;
};

}  // namespace passive_force_control::bridge
