#pragma once

#include <cstdint>

namespace passive_force_control::bridge {

enum class SequenceResult {
  kFirst,      // first message of the stream
  kInOrder,    // seq = last + 1
  kGap,        // seq > last + 1: messages were lost (missed() tells how many)
  kRepeated,   // seq <= last: duplicate or reordered; the caller drops it
  kRestarted,  // the sender restarted (several consecutive messages from a lower seq)
};

const char* toString(SequenceResult result);

/// Per-channel sequence bookkeeping: lost, repeated and reordered messages of one LCM stream.
/// A sender that restarts from a lower seq is accepted again after `restart_after` consecutive
/// messages, so one stray old packet cannot reset the stream but a restarted world can.
class SequenceTracker {
 public:
  explicit SequenceTracker(int restart_after = 5);

  SequenceResult observe(int64_t seq);
  /// A new sender is known to take over (a restarted vehicle stack): its first message is
  /// kFirst, whatever its seq. The counters keep what they counted.
  void expectNewSender() {
    started_ = false;
    backward_run_ = 0;
  }

  /// A restored world continues the stream it saw before its restart (world_restart): as if
  /// `last` had been the latest message, with the counters it had then.
  void resume(bool started, int64_t last, uint64_t gaps, uint64_t missed_total, uint64_t repeated,
              uint64_t restarts) {
    started_ = started;
    last_ = last;
    backward_run_ = 0;
    gaps_ = gaps;
    missed_total_ = missed_total;
    repeated_ = repeated;
    restarts_ = restarts;
  }

  bool started() const { return started_; }
  int64_t last() const { return last_; }
  /// Messages missed by the latest kGap.
  int64_t lastMissed() const { return last_missed_; }
  uint64_t gaps() const { return gaps_; }
  uint64_t missedTotal() const { return missed_total_; }
  uint64_t repeated() const { return repeated_; }
  uint64_t restarts() const { return restarts_; }

 private:
  int restart_after_;
  bool started_ = false;
  int64_t last_ = 0;
  int64_t last_missed_ = 0;
  int backward_run_ = 0;
  int64_t backward_last_ = 0;
  uint64_t gaps_ = 0;
  uint64_t missed_total_ = 0;
  uint64_t repeated_ = 0;
  uint64_t restarts_ = 0;
};

}  // namespace passive_force_control::bridge
