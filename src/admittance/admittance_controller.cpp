#include "passive_force_control/admittance/admittance_controller.h"

#include <algorithm>
#include <cmath>

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::admittance {

namespace {
std::array<AdmittanceAxis, kAdmittanceAxisCount> makeAxes(const AdmittanceParameters& p) {
  const double dt = p.controlPeriod();
  return {AdmittanceAxis(p.axes[0], dt), AdmittanceAxis(p.axes[1], dt),
          AdmittanceAxis(p.axes[2], dt), AdmittanceAxis(p.axes[3], dt)};
}
}  // namespace

AdmittanceController::AdmittanceController(const AdmittanceParameters& parameters)
    : parameters_(parameters), fsm_(parameters), axes_(makeAxes(parameters)) {
  for (int i = 0; i < kAdmittanceAxisCount; ++i) {
    gates_[i] =
        AdmittanceForceGate(parameters.axes[i].threshold_on, parameters.axes[i].threshold_off);
  }
}

AdmittancePose AdmittanceController::referenceFor(const AdmittancePose& desired) const {
  if (fsm_.state() == AdmittanceState::kCollision) return safe_reference_;
  AdmittancePose r;
  for (int i = 0; i < 3; ++i) r.position[i] = desired.position[i] + axes_[i].offset();
  // The yaw offset is the winding of the virtual torsion spring and is not wrapped; the
  // reference angle is.
  r.yaw = model::wrapAngle(desired.yaw + axes_[kAxisYaw].offset());
  return r;
}

void AdmittanceController::stopAxes() {
  for (int i = 0; i < kAdmittanceAxisCount; ++i) {
    axes_[i].stop();
    gates_[i].reset();
  }
}

void AdmittanceController::computeSafeReference(const AdmittanceVehicleState& vehicle) {
  const AdmittanceCollisionParameters& c = parameters_.collision;
  const AdmittancePose& current = last_reference_;
  safe_reference_.yaw = current.yaw;
  if (c.safe_mode == AdmittanceCollisionParameters::SafeMode::kFixed) {
    safe_reference_.position = c.safe_position;
    return;
  }
  // Retreat: the obstacle pushes the vehicle away from itself, so move along the horizontal
  // force, from where the vehicle is (or, without odometry, from the reference).
  const Eigen::Vector3d base = vehicle.valid ? vehicle.position : current.position;
  const Eigen::Vector2d f_xy = fsm_.correctedWrench().head<2>();
  const double n = f_xy.norm();
  safe_reference_.position = base;
  if (n > 1e-9) safe_reference_.position.head<2>() += c.retreat_distance * f_xy / n;
  safe_reference_.position.z() = current.position.z();
}

const AdmittanceOutput& AdmittanceController::step(const Eigen::Vector4d& raw_wrench,
                                                   const AdmittancePose& desired,
                                                   const AdmittanceVehicleState& vehicle) {
  if (!have_reference_) {
    last_reference_ = referenceFor(desired);
    have_reference_ = true;
  }
  const AdmittancePose current = referenceFor(desired);
  const bool hovering = vehicle.valid &&
                        vehicle.velocity.norm() < parameters_.calibration.hover_speed &&
                        (vehicle.position - current.position).norm() <
                            parameters_.calibration.hover_position_tolerance;

  const AdmittanceFsmEvent event = fsm_.step(raw_wrench, hovering);
  if (event.landing_window_opened) {
    for (int i = 0; i < kAdmittanceAxisCount; ++i) landing_snapshot_[i] = axes_[i].offset();
  }
  output_.admitted_wrench.setZero();
  translational_limited_ = false;
  switch (event.transition) {
    case AdmittanceTransition::kLanded:
      // Undo what the ground reaction did to the reference during T_landing.
      for (int i = 0; i < kAdmittanceAxisCount; ++i) axes_[i].reset(landing_snapshot_[i], 0.0);
      stopAxes();
      break;
    case AdmittanceTransition::kCollision:
      computeSafeReference(vehicle);
      stopAxes();
      break;
    case AdmittanceTransition::kCalibrationStarted:
    case AdmittanceTransition::kEngaged:
    case AdmittanceTransition::kResumed:
      stopAxes();  // engaged starts at rest, with fresh gates
      break;
    default:
      break;
  }

  if (fsm_.state() == AdmittanceState::kEngaged &&
      event.transition != AdmittanceTransition::kEngaged &&
      event.transition != AdmittanceTransition::kResumed) {
    const Eigen::Vector4d& f = fsm_.correctedWrench();
    Eigen::Vector3d before;
    for (int i = 0; i < 3; ++i) before[i] = axes_[i].offset();
    Eigen::Vector4d admitted = Eigen::Vector4d::Zero();
    for (int i = 0; i < kAdmittanceAxisCount; ++i) {
      if (parameters_.axes[i].enabled) admitted[i] = gates_[i].filter(f[i]);
    }
    if (parameters_.horizontal_gate && parameters_.axes[kAxisX].enabled) {
      // One gate on |F_xy| (x thresholds); the y gate mirrors it for the status.
      const bool open = gates_[kAxisX].filter(std::hypot(f[kAxisX], f[kAxisY])) != 0.0;
      gates_[kAxisY] = gates_[kAxisX];
      admitted[kAxisX] = open ? f[kAxisX] : 0.0;
      admitted[kAxisY] = open ? f[kAxisY] : 0.0;
    }
    for (int i = 0; i < kAdmittanceAxisCount; ++i) {
      if (!parameters_.axes[i].enabled) continue;
      output_.admitted_wrench[i] = admitted[i];
      axes_[i].step(admitted[i]);
    }
    limitTranslationalSpeed(before);
    limitReferenceLead(desired, vehicle);
  }
  output_.transition = event.transition;
  output_.resume = event.resume;
  fillOutput(desired);
  return output_;
}

void AdmittanceController::limitTranslationalSpeed(const Eigen::Vector3d& before) {
  const double v_max = parameters_.max_translational_speed;
  Eigen::Vector3d rate, moved;
  for (int i = 0; i < 3; ++i) {
    rate[i] = axes_[i].rate();
    moved[i] = axes_[i].offset() - before[i];
  }
  const double excess =
      std::max(rate.norm() / v_max, moved.norm() / (v_max * parameters_.controlPeriod()));
  translational_limited_ = excess > 1.0;
  if (!translational_limited_) return;
  // Scale the three axes alike: the reference keeps moving along the force.
  const double s = 1.0 / excess;
  for (int i = 0; i < 3; ++i) axes_[i].reset(before[i] + s * moved[i], s * rate[i]);
}

void AdmittanceController::limitReferenceLead(const AdmittancePose& desired,
                                              const AdmittanceVehicleState& vehicle) {
  if (!vehicle.valid) return;
  Eigen::Vector3d lead = Eigen::Vector3d::Zero();
  for (int i = 0; i < 3; ++i) {
    if (parameters_.axes[i].enabled) {
      lead[i] = desired.position[i] + axes_[i].offset() - vehicle.position[i];
    }
  }
  const double n = lead.norm();
  if (n <= parameters_.max_reference_lead) return;
  const Eigen::Vector3d u = lead / n;
  const Eigen::Vector3d excess = (n - parameters_.max_reference_lead) * u;
  Eigen::Vector3d rate;
  for (int i = 0; i < 3; ++i) rate[i] = axes_[i].rate();
  const double outward = rate.dot(u);
  if (outward > 0.0) rate -= outward * u;  // no further run-away, motion back stays
  for (int i = 0; i < 3; ++i) {
    if (parameters_.axes[i].enabled) axes_[i].reset(axes_[i].offset() - excess[i], rate[i]);
  }
  translational_limited_ = true;
}

void AdmittanceController::fillOutput(const AdmittancePose& desired) {
  output_.reference = referenceFor(desired);
  last_reference_ = output_.reference;
  have_reference_ = true;
  output_.state = fsm_.state();
  output_.corrected_wrench = fsm_.correctedWrench();
  for (int i = 0; i < kAdmittanceAxisCount; ++i) {
    output_.offset[i] = axes_[i].offset();
    output_.offset_rate[i] = axes_[i].rate();
    output_.axis_active[i] = parameters_.axes[i].enabled && gates_[i].active() &&
                             fsm_.state() == AdmittanceState::kEngaged;
    output_.axis_limited[i] = axes_[i].limited() || (i < 3 && translational_limited_);
  }
}

void AdmittanceController::hold() {
  stopAxes();
  for (int i = 0; i < kAdmittanceAxisCount; ++i) output_.offset_rate[i] = 0.0;
}

AdmittanceCommandResult AdmittanceController::engage() {
  const AdmittanceCommandResult r = fsm_.engage();
  if (r.success) stopAxes();
  return r;
}

AdmittanceCommandResult AdmittanceController::disengage() {
  const AdmittanceCommandResult r = fsm_.disengage();
  if (r.success) stopAxes();
  return r;
}

AdmittanceCommandResult AdmittanceController::recalibrate() {
  const AdmittanceCommandResult r = fsm_.recalibrate();
  if (r.success) stopAxes();
  return r;
}

AdmittanceResumeResult AdmittanceController::resume(const AdmittanceStoredCalibration& stored,
                                                    const std::string& current_run_id) {
  return fsm_.resume(stored, current_run_id, parameters_.resume_calibration);
}

AdmittanceCommandResult AdmittanceController::reset(const AdmittancePose& desired) {
  const AdmittanceCommandResult r = fsm_.reset();
  if (!r.success) return r;
  for (int i = 0; i < 3; ++i) {
    axes_[i].reset(safe_reference_.position[i] - desired.position[i], 0.0);
  }
  axes_[kAxisYaw].reset(model::wrapAngle(safe_reference_.yaw - desired.yaw), 0.0);
  stopAxes();
  fillOutput(desired);
  output_.transition = AdmittanceTransition::kReset;
  return r;
}

}  // namespace passive_force_control::admittance
