#include "passive_force_control/admittance/admittance_fsm.h"

#include <algorithm>
#include <cmath>

namespace passive_force_control::admittance {

namespace {
int stepsFor(double duration, double period) {
  return std::max(1, static_cast<int>(std::lround(duration / period)));
}
}  // namespace

const char* toString(AdmittanceState state) {
  switch (state) {
    case AdmittanceState::kIdle:
      return "idle";
    case AdmittanceState::kCalibrating:
      return "calibrating";
    case AdmittanceState::kEngaged:
      return "engaged";
    case AdmittanceState::kCollision:
      return "collision";
  }
  return "unknown";
}

const char* toString(AdmittanceTransition transition) {
  switch (transition) {
    case AdmittanceTransition::kNone:
      return "none";
    case AdmittanceTransition::kCalibrationStarted:
      return "calibration started";
    case AdmittanceTransition::kEngaged:
      return "engaged (offset calibrated)";
    case AdmittanceTransition::kLanded:
      return "landing detected: disengaged";
    case AdmittanceTransition::kDisengaged:
      return "disengaged on request";
    case AdmittanceTransition::kCollision:
      return "collision detected: safe reference";
    case AdmittanceTransition::kReset:
      return "reset after collision";
    case AdmittanceTransition::kResumed:
      return "engaged (stored calibration resumed)";
  }
  return "unknown";
}

const char* toString(AdmittanceResumeResult result) {
  switch (result) {
    case AdmittanceResumeResult::kNone:
      return "none";
    case AdmittanceResumeResult::kPending:
      return "accepted, airborne check for T_landing";
    case AdmittanceResumeResult::kResumed:
      return "resumed";
    case AdmittanceResumeResult::kDisabled:
      return "resume_calibration is off";
    case AdmittanceResumeResult::kMissing:
      return "no stored calibration";
    case AdmittanceResumeResult::kWrongLength:
      return "stored offset is not [F_x, F_y, F_z, tau_z]";
    case AdmittanceResumeResult::kNotFinite:
      return "stored offset or time is not a finite number";
    case AdmittanceResumeResult::kOutOfLimits:
      return "stored offset out of the FSM's limits (|F| < collision threshold, F_z <= F_bar)";
    case AdmittanceResumeResult::kNoRunId:
      return "no /run_id: the stored entry cannot be matched to this run";
    case AdmittanceResumeResult::kOtherRun:
      return "stored in another run (/run_id differs)";
    case AdmittanceResumeResult::kOnGround:
      return "on the ground (F_z above F_bar at the start)";
    case AdmittanceResumeResult::kNotIdle:
      return "not idle (a command came first)";
  }
  return "unknown";
}

AdmittanceFsm::AdmittanceFsm(const AdmittanceParameters& parameters)
    : calibration_(parameters.calibration),
      landing_(parameters.landing),
      collision_(parameters.collision),
      calibration_samples_required_(
          stepsFor(parameters.calibration.duration, parameters.controlPeriod())),
      landing_steps_required_(stepsFor(parameters.landing.duration, parameters.controlPeriod())),
      hover_steps_required_(static_cast<int>(
          std::lround(parameters.calibration.hover_time / parameters.controlPeriod()))),
      auto_engage_armed_(parameters.calibration.auto_engage) {}

void AdmittanceFsm::enter(AdmittanceState state, AdmittanceTransition why,
                          AdmittanceFsmEvent* event) {
  state_ = state;
  last_transition_ = why;
  landing_steps_ = 0;
  hover_steps_ = 0;
  if (event != nullptr) event->transition = why;
}

void AdmittanceFsm::startCalibration() {
  calibration_sum_.setZero();
  calibration_samples_ = 0;
}

AdmittanceFsmEvent AdmittanceFsm::step(const Eigen::Vector4d& raw_wrench, bool hovering) {
  AdmittanceFsmEvent event;
  corrected_ = raw_wrench - bias_;
  // Ground reaction is upward: positive F_z in the ENU world frame (see the parameters).
  const bool pushed_up = landing_.enabled && corrected_[kAxisZ] > landing_.force_threshold;

  switch (state_) {
    case AdmittanceState::kIdle: {
      if (resume_pending_) {
        // Airborne check on the stored offset (F_bar even if landing detection is off: the
        // threshold is the FSM's one notion of standing on the ground).
        if (raw_wrench[kAxisZ] - resume_bias_[kAxisZ] > landing_.force_threshold) {
          resume_pending_ = false;
          event.resume = AdmittanceResumeResult::kOnGround;
        } else if (++resume_steps_ >= landing_steps_required_) {
          resume_pending_ = false;
          bias_ = resume_bias_;
          corrected_ = raw_wrench - bias_;
          enter(AdmittanceState::kEngaged, AdmittanceTransition::kResumed, &event);
          event.resume = AdmittanceResumeResult::kResumed;
        }
        break;  // no automatic engagement while the resume is pending
      }
      const bool hover = hovering && !pushed_up;
      hover_steps_ = hover ? hover_steps_ + 1 : 0;
      if (auto_engage_armed_ && hover && hover_steps_ >= hover_steps_required_) {
        startCalibration();
        enter(AdmittanceState::kCalibrating, AdmittanceTransition::kCalibrationStarted, &event);
      }
      break;
    }
    case AdmittanceState::kCalibrating:
    case AdmittanceState::kEngaged: {
      // Collision first: it must trigger in the very step |F| crosses the threshold.
      if (collision_.enabled && corrected_.head<3>().norm() > collision_.force_threshold) {
        enter(AdmittanceState::kCollision, AdmittanceTransition::kCollision, &event);
        break;
      }
      if (pushed_up) {
        if (landing_steps_ == 0) event.landing_window_opened = true;
        ++landing_steps_;
        if (landing_steps_ >= landing_steps_required_) {
          enter(AdmittanceState::kIdle, AdmittanceTransition::kLanded, &event);
          break;
        }
      } else {
        landing_steps_ = 0;
      }
      if (state_ == AdmittanceState::kCalibrating) {
        calibration_sum_ += raw_wrench;
        ++calibration_samples_;
        if (calibration_samples_ >= calibration_samples_required_) {
          bias_ = calibration_sum_ / static_cast<double>(calibration_samples_);
          corrected_ = raw_wrench - bias_;
          const int landing_steps = landing_steps_;
          enter(AdmittanceState::kEngaged, AdmittanceTransition::kEngaged, &event);
          landing_steps_ = landing_steps;  // a landing in progress keeps counting
        }
      }
      break;
    }
    case AdmittanceState::kCollision:
      break;  // stays until reset()
  }
  return event;
}

bool AdmittanceFsm::offsetWithinLimits(const Eigen::Vector4d& offset) const {
  // A calibration averages raw estimates of steps that triggered neither a collision (|F| >
  // F_collision) nor, in the automatic start, the ground check (F_z > F_bar).
  return offset.allFinite() && offset.head<3>().norm() < collision_.force_threshold &&
         offset[kAxisZ] <= landing_.force_threshold;
}

AdmittanceResumeResult AdmittanceFsm::resume(const AdmittanceStoredCalibration& stored,
                                             const std::string& current_run_id, bool enabled) {
  if (!enabled) return AdmittanceResumeResult::kDisabled;
  if (state_ != AdmittanceState::kIdle || resume_pending_) return AdmittanceResumeResult::kNotIdle;
  if (stored.offset.size() != static_cast<std::size_t>(kAdmittanceAxisCount)) {
    return AdmittanceResumeResult::kWrongLength;
  }
  const Eigen::Vector4d offset(stored.offset[0], stored.offset[1], stored.offset[2],
                               stored.offset[3]);
  if (!offset.allFinite() || !std::isfinite(stored.time)) {
    return AdmittanceResumeResult::kNotFinite;
  }
  if (!offsetWithinLimits(offset)) return AdmittanceResumeResult::kOutOfLimits;
  if (current_run_id.empty()) return AdmittanceResumeResult::kNoRunId;
  if (stored.run_id != current_run_id) return AdmittanceResumeResult::kOtherRun;
  resume_pending_ = true;
  resume_bias_ = offset;
  resume_steps_ = 0;
  return AdmittanceResumeResult::kPending;
}

AdmittanceCommandResult AdmittanceFsm::engage() {
  resume_pending_ = false;  // an operator's command wins over a pending resume
  auto_engage_armed_ = calibration_.auto_engage;
  switch (state_) {
    case AdmittanceState::kIdle:
      startCalibration();
      enter(AdmittanceState::kCalibrating, AdmittanceTransition::kCalibrationStarted, nullptr);
      return {true, "calibrating, engaged after T_avg"};
    case AdmittanceState::kCalibrating:
      return {true, "already calibrating"};
    case AdmittanceState::kEngaged:
      return {true, "already engaged"};
    case AdmittanceState::kCollision:
      return {false, "in collision mode: reset first"};
  }
  return {false, "unknown state"};
}

AdmittanceCommandResult AdmittanceFsm::disengage() {
  resume_pending_ = false;
  auto_engage_armed_ = false;  // a pilot's disengage is not undone by the automatic engagement
  switch (state_) {
    case AdmittanceState::kIdle:
      return {true, "already idle"};
    case AdmittanceState::kCalibrating:
    case AdmittanceState::kEngaged:
      enter(AdmittanceState::kIdle, AdmittanceTransition::kDisengaged, nullptr);
      return {true, "disengaged: offset frozen"};
    case AdmittanceState::kCollision:
      return {false, "in collision mode: reset first"};
  }
  return {false, "unknown state"};
}

AdmittanceCommandResult AdmittanceFsm::recalibrate() {
  if (state_ == AdmittanceState::kCollision) return {false, "in collision mode: reset first"};
  resume_pending_ = false;
  startCalibration();
  enter(AdmittanceState::kCalibrating, AdmittanceTransition::kCalibrationStarted, nullptr);
  return {true, "recalibrating, engaged after T_avg"};
}

AdmittanceCommandResult AdmittanceFsm::reset() {
  if (state_ != AdmittanceState::kCollision) return {false, "not in collision mode"};
  enter(AdmittanceState::kIdle, AdmittanceTransition::kReset, nullptr);
  return {true, "collision cleared: idle at the safe reference"};
}

}  // namespace passive_force_control::admittance
