#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "passive_force_control/model/rigid_body_state.h"
#include "passive_force_control/mpc/linear_mpc.h"
#include "passive_force_control/mpc/linear_mpc_failsafe.h"
#include "passive_force_control/mpc/linear_mpc_reference.h"

namespace passive_force_control::mpc {

/// What became of one odometry message.
enum class OdometryUse {
  kUsed,       // the MPC computed the command from it
  kUnusable,   // refused by the message conversion (NaN/Inf, quaternion, frame, stamp)
  kStale,      // older than odometry_timeout when it arrived
  kBackwards,  // stamp not after the last used one
};
const char* toString(OdometryUse use);

/// The command for one odometry message (there is always one: the hardware link waits for it)
/// and what the wrapper tells the operator about it.
struct SupervisorStep {
  AttitudeThrustCommand command;
  OdometryUse use = OdometryUse::kUsed;
  bool failsafe = false;        // the command is the failsafe one
  bool initial_hold = false;    // this message set the hold reference (no reference yet)
  double resumed_after = -1.0;  // >= 0: the MPC left the failsafe (reset) after this long [s]
  double age = 0.0;             // arrival time - stamp [s]
  double solve_microseconds = 0.0;
};

/// Everything the supervisor refused or did, for diagnostics and tests.
struct SupervisorCounters {
  unsigned commands = 0;  // MPC commands (not failsafe)
  unsigned rejected_reference = 0;
  unsigned rejected_trajectory = 0;
  unsigned rejected_odometry = 0;
  unsigned stale_odometry = 0;
  unsigned odometry_backwards = 0;
  unsigned rejected_wrench = 0;
  unsigned failsafe_commands = 0;
  double last_solve_us = 0.0;
  double max_solve_us = 0.0;
  double mean_solve_us = 0.0;
  std::string last_rejection = "none";

  /// The counts with their report names (diagnostics keys).
  std::array<std::pair<const char*, unsigned>, 8> named() const;
};

/// The values of diagnostic_msgs/DiagnosticStatus OK, WARN, ERROR.
enum class SupervisorLevel : std::uint8_t { kOk = 0, kWarn = 1, kError = 2 };

/// The safety logic around LinearMpc, without ROS: which odometry reaches the MPC (fresh,
/// stamps increasing), the initial hold at the first usable odometry when no reference came,
/// the failsafe command (level, hover thrust, then slow descent; linear_mpc_failsafe.h) for
/// unusable odometry and for a stream that stops (watchdog), and the MPC reset when usable
/// odometry returns. References are checked against the flight volume before the MPC gets
/// them; a refused one leaves the last safe reference in place. Times are seconds: `now` on the
/// clock of the stamps (ROS time, simulated in a simulation), `wall_now` on the wall clock.
class LinearMpcSupervisor {
 public:
  /// `solver` as for LinearMpc (nullptr: the one `params` names).
  LinearMpcSupervisor(const LinearMpcParameters& params, const LinearMpcSafetyParameters& safety,
                      std::unique_ptr<LinearMpcQpSolver> solver = nullptr);

  /// A pose to hold: checked against the flight volume, then given to the MPC.
  ReferenceCheck setReference(const MpcReferencePoint& hold);
  /// A trajectory: every point checked, then given to the MPC. kNotFinite if the MPC refused it.
  ReferenceCheck setTrajectory(const MpcReferenceTrajectory& trajectory);
  /// Counts a refusal the wrapper found before the supervisor (frame, message shape).
  void countRejectedReference(const std::string& why);
  void countRejectedTrajectory(const std::string& why);
  void countRejectedWrench(const std::string& why);

  /// A converted, validated odometry sample stamped `stamp` that arrived at `now`.
  SupervisorStep onOdometry(const model::RigidBodyState& state, double stamp, double now,
                            double wall_now);
  /// A message the conversion refused (`why` for the diagnostics): the failsafe command.
  SupervisorStep onUnusableOdometry(const std::string& why, double now);
  /// Watchdog, at failsafe_rate: the failsafe command once both clocks have seen no usable
  /// odometry for longer than odometry_timeout (after the first one; before it nothing flies).
  /// Both must agree: in a lockstep simulation the simulated clock may run a few steps ahead of
  /// the odometry being processed, and a paused simulation stops the stream without a fault.
  std::optional<AttitudeThrustCommand> onWatchdog(double now, double wall_now);
  /// Seconds from (now, wall_now) on either clock after which onWatchdog() returns the failsafe
  /// command if no usable odometry comes: negative once it does, +infinity before the first
  /// odometry (never armed). A watchdog may sleep that long (docs/performance.md).
  double watchdogDelay(double now, double wall_now) const;

  /// Failsafe: ERROR; no odometry yet or the LQR fallback: WARN; else OK "tracking".
  SupervisorLevel health(const char** summary) const;
  bool hasOdometry() const { return has_odometry_; }
  bool inFailsafe() const { return lost_since_.has_value(); }
  /// Seconds since the last usable odometry (ROS clock), 0 before the first.
  double silence(double now) const { return has_odometry_ ? now - last_used_time_ : 0.0; }
  const SupervisorCounters& counters() const { return counters_; }
  LinearMpc& mpc() { return mpc_; }
  const LinearMpc& mpc() const { return mpc_; }
  const LinearMpcParameters& parameters() const { return params_; }
  const LinearMpcSafetyParameters& safety() const { return safety_; }

 private:
  SupervisorStep failsafe(OdometryUse use, const std::string& why, double now);

  LinearMpcParameters params_;
  LinearMpcSafetyParameters safety_;
  LinearMpc mpc_;
  SupervisorCounters counters_;
  bool has_reference_ = false;
  bool holding_initial_ = false;
  bool has_odometry_ = false;
  double last_stamp_ = 0.0;           // of the last used odometry
  double last_used_time_ = 0.0;       // stamp of the last usable odometry
  double last_used_wall_ = 0.0;       // wall time it arrived
  std::optional<double> lost_since_;  // ROS time the failsafe counts from
};

}  // namespace passive_force_control::mpc
