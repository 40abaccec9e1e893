#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "passive_force_control/admittance/admittance_parameters.h"

namespace passive_force_control::admittance {

/// States of the admittance FSM (paper V-C/V-D, after Augugliaro & D'Andrea, ECC 2013). The
/// numbers are those of AdmittanceStatus.msg.
enum class AdmittanceState : std::uint8_t {
  kIdle = 0,         // landed or disengaged: the force is not used, the offset is frozen
  kCalibrating = 1,  // hovering: averaging the wrench estimate for T_avg (the offset is frozen)
  kEngaged = 2,      // the admittance runs on (wrench - offset), gated per axis
  kCollision = 3,    // |F| exceeded the collision threshold: safe reference until reset
};

enum class AdmittanceTransition : std::uint8_t {
  kNone = 0,
  kCalibrationStarted,  // idle -> calibrating (engage command or automatic once hovering)
  kEngaged,             // calibrating -> engaged (T_avg elapsed, offset stored)
  kLanded,              // calibrating/engaged -> idle (F_z > F_bar for T_landing)
  kDisengaged,          // calibrating/engaged -> idle (disengage command)
  kCollision,           // calibrating/engaged -> collision (|F| > collision threshold)
  kReset,               // collision -> idle (reset command)
  kResumed,             // idle -> engaged (a stored calibration resumed after a restart)
};

/// An offset calibration an earlier instance of this controller completed and stored (the
/// nodelet keeps it on the parameter server, which outlives a restarted stack). Untrusted: the
/// values are checked by AdmittanceFsm::resume before use.
struct AdmittanceStoredCalibration {
  std::vector<double> offset;  // [F_x, F_y, F_z, tau_z] as stored (any length: checked)
  std::string run_id;          // the ROS master's /run_id when it was stored
  double time = 0.0;           // when the calibration completed [s, sim time]
};

/// What became of a stored calibration (AdmittanceFsm::resume and the steps after it).
enum class AdmittanceResumeResult : std::uint8_t {
  kNone = 0,     // nothing offered (or still pending: see AdmittanceFsm::resumePending)
  kPending,      // accepted: the airborne check runs for the first T_landing of steps
  kResumed,      // airborne: engaged on the stored offset
  kDisabled,     // resume_calibration is false
  kMissing,      // nothing stored
  kWrongLength,  // the offset is not [F_x, F_y, F_z, tau_z]
  kNotFinite,    // NaN/Inf (or not a number) in the offset, or its time
  kOutOfLimits,  // an offset no calibration of this FSM could have produced (see resume)
  kNoRunId,      // the current run has no id: a stored entry cannot be matched to it
  kOtherRun,     // stored in another run (another ROS master)
  kOnGround,     // F_z less the stored offset above F_bar in the first T_landing: on the ground
  kNotIdle,      // the FSM is not idle (a command came first), or a command cancelled it
};
const char* toString(AdmittanceResumeResult result);

const char* toString(AdmittanceState state);
const char* toString(AdmittanceTransition transition);

/// Result of a command (the services): success and a human-readable reason.
struct AdmittanceCommandResult {
  bool success = false;
  const char* message = "";
};

/// What happened in one FSM step.
struct AdmittanceFsmEvent {
  AdmittanceTransition transition = AdmittanceTransition::kNone;
  /// F_z just rose above F_bar: the controller snapshots its offset so that a confirmed landing
  /// can undo what the ground reaction did to the reference during T_landing.
  bool landing_window_opened = false;
  /// kResumed or kOnGround in the step that decided a pending resume, else kNone.
  AdmittanceResumeResult resume = AdmittanceResumeResult::kNone;
};

/// The finite state machine alone: it decides from the raw wrench estimate [F_x, F_y, F_z,
/// tau_z] (world force, torque about z_B) and a hovering flag what the admittance may do. Time
/// is counted in control steps of the configured period, so every timer is exact to one step.
///
///   idle --engage / auto (hovering for hover_time, F_z < F_bar)--> calibrating
///   calibrating --T_avg elapsed: offset = mean wrench--> engaged
///   calibrating | engaged --F_z > F_bar for T_landing--> idle (landed)
///   calibrating | engaged --disengage--> idle
///   calibrating | engaged --|F - offset| > F_collision--> collision
///   collision --reset--> idle
///   idle | engaged --recalibrate--> calibrating
///   idle --resume (a stored offset), T_landing without a ground reaction--> engaged
class AdmittanceFsm {
 public:
  explicit AdmittanceFsm(const AdmittanceParameters& parameters);

  /// One control step. `hovering`: the vehicle is near its reference and slow (used only for
  /// the automatic engagement). No allocation.
  AdmittanceFsmEvent step(const Eigen::Vector4d& raw_wrench, bool hovering);

  AdmittanceCommandResult engage();
  AdmittanceCommandResult disengage();
  AdmittanceCommandResult recalibrate();
  AdmittanceCommandResult reset();

  /// A restarted stack's resume of the offset its predecessor calibrated in this run, instead
  /// of calibrating again under whatever load hangs on the vehicle now. Accepted (kPending)
  /// only while idle, with `enabled`, a stored entry of four finite values within the FSM's own
  /// limits (|F| below the collision threshold, F_z at most F_bar: what a calibration that
  /// triggered neither could average; tau_z finite) and `stored.run_id` equal to the non-empty
  /// `current_run_id`. Then the FSM decides by its own notion of landed: if F_z less the stored
  /// offset stays at or below F_bar for the first T_landing of steps, it is airborne and engages
  /// on the stored offset (kResumed, axes at rest); one step above F_bar means it stands on the
  /// ground and the resume is dropped (kOnGround): it calibrates anew as at any start. While
  /// pending it stays idle (the reference is the desired pose) and does not auto-engage; a
  /// command (engage, disengage, recalibrate) cancels it. Not on the hot path (allocates
  /// nothing, but reads a vector and a string once).
  AdmittanceResumeResult resume(const AdmittanceStoredCalibration& stored,
                                const std::string& current_run_id, bool enabled);
  bool resumePending() const { return resume_pending_; }
  /// The offset a pending resume would engage on.
  const Eigen::Vector4d& resumeOffset() const { return resume_bias_; }
  /// The limits a stored offset must meet (see resume).
  bool offsetWithinLimits(const Eigen::Vector4d& offset) const;

  AdmittanceState state() const { return state_; }
  /// Wrench offset subtracted from the estimate (zero until the first calibration completes).
  const Eigen::Vector4d& bias() const { return bias_; }
  /// raw - bias of the last step.
  const Eigen::Vector4d& correctedWrench() const { return corrected_; }
  AdmittanceTransition lastTransition() const { return last_transition_; }
  /// Steps in a row with F_z above F_bar, and the number that confirms a landing.
  int landingSteps() const { return landing_steps_; }
  int landingStepsRequired() const { return landing_steps_required_; }
  /// Samples averaged so far in this calibration, and the number T_avg needs.
  int calibrationSamples() const { return calibration_samples_; }
  int calibrationSamplesRequired() const { return calibration_samples_required_; }
  /// Fractions in [0, 1] for the status: of T_landing, and of T_avg while calibrating (else 0).
  double landingProgress() const {
    return static_cast<double>(landing_steps_) / landing_steps_required_;
  }
  double calibrationProgress() const {
    return state() == AdmittanceState::kCalibrating
               ? static_cast<double>(calibration_samples_) / calibration_samples_required_
               : 0.0;
  }
  bool autoEngageArmed() const { return auto_engage_armed_; }

 private:
  void enter(AdmittanceState state, AdmittanceTransition why, AdmittanceFsmEvent* event);
  void startCalibration();

  AdmittanceCalibrationParameters calibration_;
  AdmittanceLandingParameters landing_;
  AdmittanceCollisionParameters collision_;
  int calibration_samples_required_;
  int landing_steps_required_;
  int hover_steps_required_;

  AdmittanceState state_ = AdmittanceState::kIdle;
  AdmittanceTransition last_transition_ = AdmittanceTransition::kNone;
  bool auto_engage_armed_;
  Eigen::Vector4d bias_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d corrected_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d calibration_sum_ = Eigen::Vector4d::Zero();
  int calibration_samples_ = 0;
  int landing_steps_ = 0;
  int hover_steps_ = 0;
  bool resume_pending_ = false;
  Eigen::Vector4d resume_bias_ = Eigen::Vector4d::Zero();
  int resume_steps_ = 0;  // steps of the airborne check so far
};

}  // namespace passive_force_control::admittance
