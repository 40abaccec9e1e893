#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "passive_force_control/admittance/admittance_controller.h"
#include "passive_force_control/admittance/admittance_desired_trajectory.h"

namespace passive_force_control::admittance {

/// The inputs whose rejections are counted (status, diagnostics).
enum class AdmittanceInput { kWrench, kDesired, kOdometry };

struct AdmittanceCounters {
  unsigned rejected_wrench = 0;
  unsigned rejected_desired = 0;
  unsigned rejected_odometry = 0;
  unsigned stale_events = 0;
  unsigned clock_resets = 0;
};

/// What one wrench sample did.
enum class AdmittanceWrenchResult {
  kStepped,    // the law advanced `steps` periods (0 is possible): publish `reference`
  kNoDesired,  // taken into the time base, but no desired pose/trajectory yet: nothing to publish
  kNotFinite,  // rejected: NaN/Inf
  kNoStamp,    // rejected: stamp <= 0
  kNotAfter,   // rejected: stamp at or before the previous one (and no clock reset)
};
const char* toString(AdmittanceWrenchResult r);

/// The operator commands (the nodelet's std_srvs/Trigger services, named by toString).
enum class AdmittanceCommand { kEngage, kDisengage, kRecalibrate, kReset };
constexpr std::array<AdmittanceCommand, 4> kAdmittanceCommands{
    AdmittanceCommand::kEngage, AdmittanceCommand::kDisengage, AdmittanceCommand::kRecalibrate,
    AdmittanceCommand::kReset};
const char* toString(AdmittanceCommand c);

/// What a log line is about: the caller throttles the repeating kinds each on its own.
enum class AdmittanceLogKind : int {
  kTransition,        // an FSM transition (once)
  kClockReset,        // wrench stamps jumped back: time base restarted (repeats)
  kReleased,          // the wrench stream is live again (once)
  kNoDesired,         // a wrench but no desired pose yet (repeats)
  kWaiting,           // no wrench yet (repeats)
  kWentStale,         // the hold started (once)
  kHolding,           // still stale (repeats)
  kRejectedWrench,    // (repeats)
  kRejectedDesired,   // (repeats)
  kRejectedOdometry,  // (repeats)
  kCount
};
/// Log level, also the diagnostics level (OK, WARN, ERROR have these values).
enum class AdmittanceLogSeverity : unsigned char { kInfo = 0, kWarning = 1, kError = 2 };

/// One log line, formatted in place (no allocation).
struct AdmittanceLogLine {
  AdmittanceLogKind kind = AdmittanceLogKind::kTransition;
  AdmittanceLogSeverity severity = AdmittanceLogSeverity::kInfo;
  bool repeats = false;  // may come every period: the caller throttles it
  std::array<char, 192> text{};
};

/// The log lines of one call, in order; beyond the capacity the last slot holds the newest.
struct AdmittanceLog {
  static constexpr int kCapacity = 12;
  std::array<AdmittanceLogLine, kCapacity> lines{};
  int count = 0;
  /// printf-style, cut to the line's size; returns the line written.
  AdmittanceLogLine& add(AdmittanceLogKind kind, AdmittanceLogSeverity severity, bool repeats,
                         const char* format, ...) __attribute__((format(printf, 5, 6)));
};

struct AdmittanceWrenchOutcome {
  static constexpr int kMaxTransitions = 8;
  AdmittanceWrenchResult result = AdmittanceWrenchResult::kStepped;
  int steps = 0;
  bool clock_reset = false;  // the stamps jumped back by more than kAdmittanceStampRebase
  double stamp_jump = 0.0;   // by this much [s]
  bool released = false;     // the first sample after a stale hold (or the waiting start)
  AdmittancePose reference;  // with kStepped
  /// Every FSM transition of the `steps`, in order (a burst of more keeps the first ones).
  std::array<AdmittanceTransition, kMaxTransitions> transitions{};
  int transition_count = 0;
  AdmittanceLog log;  // rejection, clock reset, release, no desired, transitions

  bool rejected() const {
    return result != AdmittanceWrenchResult::kStepped &&
           result != AdmittanceWrenchResult::kNoDesired;
  }
};

/// What offering a stored calibration did (AdmittanceRunner::resume).
struct AdmittanceResumeOutcome {
  AdmittanceResumeResult result = AdmittanceResumeResult::kNone;
  AdmittanceLogLine log;  // which calibration (and from when) is pending, or why none
};

/// What one watchdog tick (one control period of the node's clock) did.
struct AdmittanceTickOutcome {
  bool waiting = false;      // no wrench ever: idle, the reference is the desired pose
  bool went_stale = false;   // this tick started the hold
  bool stale = false;        // the wrench stream is stale (or has not started)
  double wrench_age = 0.0;   // s since the last accepted wrench arrived
  bool publish = false;      // publish `reference` (frozen: it is not kept as the last one)
  AdmittancePose reference;  //
  AdmittanceLog log;         // waiting, went stale, holding
};

/// A wrench stamp this far [s] behind the previous one is a clock reset (a restarted bag or
/// simulation), not a late sample: the time base restarts.
constexpr double kAdmittanceStampRebase = 1.0;

/// The controller driven by time-stamped streams, without ROS: the wrench samples advance the
/// law by their stamps (one exact step per control period of elapsed stamp time, a phase
/// accumulator, so a faster, slower or jittery estimator keeps the law's time scale), a
/// watchdog tick on the node's clock holds the reference when the stream goes stale, and the
/// desired pose or trajectory and the odometry are kept here. Times are seconds; `now` is the
/// node's clock, stamps are the messages' header stamps.
class AdmittanceRunner {
 public:
  explicit AdmittanceRunner(const AdmittanceParameters& parameters);

  /// A wrench sample [F_x, F_y, F_z (world), tau_z (about z_B)] stamped `stamp`, arriving at
  /// `now`. Rejected ones are counted and change nothing else. No allocation.
  AdmittanceWrenchOutcome addWrench(double stamp, const Eigen::Vector4d& wrench, double now);

  /// One control period of the node's clock: stale-wrench hold and its release.
  AdmittanceTickOutcome tick(double now);

  /// The desired pose; it replaces a desired trajectory. Refused (counted, nothing changed) if
  /// not finite; then the log line is returned. The setters below do the same.
  std::optional<AdmittanceLogLine> setDesiredPose(const AdmittancePose& pose);
  /// A desired trajectory (absolute times); it replaces the desired pose. Refused (the previous
  /// desired kept) if it is empty, not finite or its times do not increase.
  std::optional<AdmittanceLogLine> setDesiredTrajectory(
      std::vector<AdmittanceDesiredTrajectory::Point> points);
  /// Odometry: world position and world velocity. Refused if not finite.
  std::optional<AdmittanceLogLine> setOdometry(double stamp, const Eigen::Vector3d& position,
                                               const Eigen::Vector3d& velocity_world);
  /// Counts a message the caller refused (frame, quaternion, ...): the log line says `why`.
  AdmittanceLogLine reject(AdmittanceInput input, const char* why);

  /// The desired pose at `time`: the trajectory sampled if one is in use, else the last desired
  /// pose. False when neither has arrived.
  bool desiredAt(double time, AdmittancePose* desired) const;
  /// The odometry as the law sees it at `stamp`: valid only within odometry_timeout of it.
  AdmittanceVehicleState vehicleAt(double stamp) const;
  /// The reference that answers a step stamped `time` when no wrench of that stamp stepped the
  /// law (lockstep chain, docs/bridge.md "Protocol"): the desired pose while no wrench has come,
  /// else the last reference (unchanged: the law only moves on a wrench); before any desired
  /// pose the start pose (holdStartPose). False only without any of them.
  bool heldReference(double time, AdmittancePose* reference) const;
  /// Where the vehicle was at its first odometry (the first call counts): what a step is
  /// answered with before the scenario sent a desired pose. Refused if not finite.
  void holdStartPose(const AdmittancePose& pose);

  /// At start: the calibration a predecessor stored (nullptr: none), and the current run's id
  /// (AdmittanceFsm::resume). The decision on the ground or airborne comes with the wrench
  /// steps after it: their log says "resumed" or why not.
  AdmittanceResumeOutcome resume(const AdmittanceStoredCalibration* stored,
                                 const std::string& current_run_id);

  /// An operator command at `now`. kReset leaves collision mode around the desired pose at
  /// `now` (or the last reference without one).
  AdmittanceCommandResult command(AdmittanceCommand command, double now);

  /// Diagnostics: error in collision, warning while stale, else ok; `text` says which.
  AdmittanceLogSeverity health(const char** text) const;

  const AdmittanceController& controller() const { return controller_; }
  const AdmittanceParameters& parameters() const { return controller_.parameters(); }
  const AdmittanceCounters& counters() const { return counters_; }
  /// The stream is stale (held) or has not started.
  bool stale() const { return stale_; }
  /// The node's-clock time after which tick() finds a live stream stale if no wrench comes
  /// (arrival of the last accepted wrench + stale_timeout); nullopt while waiting for the first
  /// wrench or stale, when every tick matters. A watchdog may sleep until then
  /// (docs/performance.md).
  std::optional<double> staleDeadline() const {
    if (stale_ || !have_wrench_) return std::nullopt;
    return last_wrench_arrival_ + parameters().stale_timeout;
  }

 private:
  AdmittanceWrenchOutcome rejectWrench(AdmittanceWrenchResult why);
  unsigned count(AdmittanceInput input);
  /// The log line of a transition that just happened (collision error, landing warning).
  void logTransition(AdmittanceTransition t, AdmittanceLog* log) const;

  AdmittanceController controller_;
  double period_;
  AdmittanceCounters counters_;

  AdmittancePose desired_pose_;
  bool have_desired_pose_ = false;
  AdmittanceDesiredTrajectory trajectory_;
  bool use_trajectory_ = false;
  AdmittanceVehicleState vehicle_;
  double odometry_stamp_ = 0.0;

  AdmittancePose start_pose_;
  bool have_start_pose_ = false;
  bool have_wrench_ = false;
  double last_wrench_stamp_ = 0.0;
  double pending_time_ = 0.0;  // stamp time not yet turned into steps, in [-T/2, T/2)
  double last_wrench_arrival_ = 0.0;
  bool stale_ = false;
  double resume_time_ = 0.0;  // when the calibration being resumed was made [s]
};

}  // namespace passive_force_control::admittance
