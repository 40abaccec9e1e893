#include "passive_force_control/bridge/sequence_tracker.h"

#include <algorithm>

namespace passive_force_control::bridge {

const char* toString(SequenceResult result) {
  switch (result) {
    case SequenceResult::kFirst:
      return "first";
    case SequenceResult::kInOrder:
      return "in order";
    case SequenceResult::kGap:
      return "gap";
    case SequenceResult::kRepeated:
      return "repeated or reordered";
    case SequenceResult::kRestarted:
      return "sender restarted";
  }
  return "unknown";
}

SequenceTracker::SequenceTracker(int restart_after) : restart_after_(std::max(1, restart_after)) {}

SequenceResult SequenceTracker::observe(int64_t seq) {
  if (!started_) {
    started_ = true;
    last_ = seq;
    return SequenceResult::kFirst;
  }
  if (seq <= last_) {
    // A restarted sender shows up as a run of consecutive seqs below the last one.
    const bool continues_run = backward_run_ > 0 && seq == backward_last_ + 1;
    backward_run_ = continues_run ? backward_run_ + 1 : 1;
    backward_last_ = seq;
    if (backward_run_ >= restart_after_) {
      backward_run_ = 0;
      last_ = seq;
      ++restarts_;
      return SequenceResult::kRestarted;
    }
    ++repeated_;
    return SequenceResult::kRepeated;
  }
  backward_run_ = 0;
  // Difference in unsigned arithmetic: a seq near INT64_MAX after a small one must not overflow.
  const uint64_t step = static_cast<uint64_t>(seq) - static_cast<uint64_t>(last_);
  last_ = seq;
  if (step == 1) {
    return SequenceResult::kInOrder;
  }
  last_missed_ = static_cast<int64_t>(std::min<uint64_t>(step - 1, INT64_MAX));
  ++gaps_;
  missed_total_ += static_cast<uint64_t>(last_missed_);
  return SequenceResult::kGap;
}

}  // namespace passive_force_control::bridge
