#include "passive_force_control/bridge/stream_order.h"

#include <algorithm>

namespace passive_force_control::bridge {

const char* toString(OrderVerdict verdict) {
  switch (verdict) {
    case OrderVerdict::kAccept:
      return "accepted";
    case OrderVerdict::kResent:
      return "re-sent";
    case OrderVerdict::kReject:
      return "backwards or implausible jump";
    case OrderVerdict::kResync:
      return "resynchronized to a restarted stream";
  }
  return "unknown";
}

StreamOrder::StreamOrder(int64_t max_step_jump, double max_stamp_jump, int resync_after)
    : max_step_jump_(std::max<int64_t>(1, max_step_jump)),
      max_stamp_jump_(std::max(0.0, max_stamp_jump)),
      resync_after_(std::max(1, resync_after)) {}

bool StreamOrder::follows(int64_t step, double stamp, int64_t prev_step, double prev_stamp) const {
  // Unsigned difference: no overflow for steps near the int64 limits.
  const uint64_t advance = static_cast<uint64_t>(step) - static_cast<uint64_t>(prev_step);
  return step > prev_step && advance <= static_cast<uint64_t>(max_step_jump_) &&
         stamp >= prev_stamp && stamp - prev_stamp <= max_stamp_jump_;
}

OrderVerdict StreamOrder::check(int64_t step, double stamp) {
  if (!started_) {
    started_ = true;
    last_step_ = step;
    last_stamp_ = stamp;
    return OrderVerdict::kAccept;
  }
  if (step == last_step_ && stamp == last_stamp_) {
    return OrderVerdict::kResent;
  }
  if (follows(step, stamp, last_step_, last_stamp_)) {
    last_step_ = step;
    last_stamp_ = stamp;
    run_ = 0;
    return OrderVerdict::kAccept;
  }
  run_ = (run_ > 0 && follows(step, stamp, run_step_, run_stamp_)) ? run_ + 1 : 1;
  run_step_ = step;
  run_stamp_ = stamp;
  if (run_ >= resync_after_) {
    last_step_ = step;
    last_stamp_ = stamp;
    run_ = 0;
    return OrderVerdict::kResync;
  }
  return OrderVerdict::kReject;
}

}  // namespace passive_force_control::bridge
