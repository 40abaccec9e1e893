#include "passive_force_control/sim/autopilot.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/sim/checkpoint_io.h"

namespace passive_force_control::sim {

Autopilot::Autopilot(const model::FireflyParameters& nominal, const AutopilotConfig& config)
    : nominal_(nominal), allocation_(nominal), config_(config) {
  config_.validate();
  const Eigen::Matrix<double, 4, model::kRotorCount>& a = allocation_.allocation();
  mixer_ = a.transpose() * (a * a.transpose()).inverse();  // right pseudo-inverse
}

model::RotorVector Autopilot::mix(const model::RotorWrench& u) const {
  const double max_sq = nominal_.max_rotor_speed * nominal_.max_rotor_speed;
  const model::RotorVector base = mixer_ * model::RotorWrench(u[0], u[1], 0.0, u[3]);
  const model::RotorVector yaw = mixer_.col(2) * u[2];
  double scale = 1.0;  // largest share of the yaw torque that keeps every rotor in range
  for (int i = 0; i < model::kRotorCount; ++i) {
    // The range, widened to include base (yaw may not worsen an already clipped rotor).
    const double lo = std::min(0.0, base[i]);
    const double hi = std::max(max_sq, base[i]);
    if (base[i] + yaw[i] < lo - 1e-12 && yaw[i] < 0.0) {
      scale = std::min(scale, (lo - base[i]) / yaw[i]);
    } else if (base[i] + yaw[i] > hi + 1e-12 && yaw[i] > 0.0) {
      scale = std::min(scale, (hi - base[i]) / yaw[i]);
    }
  }
  scale = std::clamp(scale, 0.0, 1.0);
  const model::RotorVector n_squared = base + scale * yaw;
  return n_squared.cwiseMax(0.0).cwiseMin(max_sq).cwiseSqrt();
}

bool Autopilot::clampToEnvelope(AttitudeThrustCommand& c) const {
  const AttitudeThrustCommand in = c;
  c.roll = std::clamp(c.roll, -config_.max_tilt, config_.max_tilt);
  c.pitch = std::clamp(c.pitch, -config_.max_tilt, config_.max_tilt);
  c.yaw_rate = std::clamp(c.yaw_rate, -config_.max_yaw_rate, config_.max_yaw_rate);
  c.thrust = std::clamp(c.thrust, 0.0, nominal_.maxThrust());
  return c.roll != in.roll || c.pitch != in.pitch || c.yaw_rate != in.yaw_rate ||
         c.thrust != in.thrust;
}

void Autopilot::setCommand(const AttitudeThrustCommand& command, double stamp) {
  command_ = command;
  last_stamp_ = stamp;
  mode_ = AutopilotMode::kNormal;
}

void Autopilot::setHover(double stamp) {
  AttitudeThrustCommand hover;
  hover.thrust = nominal_.totalMass() * nominal_.gravity;
  setCommand(hover, stamp);
}

bool Autopilot::update(double time, const model::RigidBodyState& s) {
  bool entered_failsafe = false;
  // Failsafe only for a vehicle that flies: a zero-thrust (disarmed) vehicle stays off.
  if (mode_ == AutopilotMode::kNormal && command_.thrust > 0.0 &&
      time - last_stamp_ > config_.failsafe_timeout + 1e-9) {
    mode_ = AutopilotMode::kFailsafeHold;
    failsafe_start_ = time;
    entered_failsafe = true;
  }
  if (mode_ == AutopilotMode::kFailsafeHold &&
      time - failsafe_start_ >= config_.failsafe_hold_time) {
    mode_ = AutopilotMode::kFailsafeDescend;
  }

  AttitudeThrustCommand c = command_;
  const Eigen::Matrix3d r = s.orientation.toRotationMatrix();
  if (mode_ != AutopilotMode::kNormal) {
    // Level attitude, no yaw rate; thrust holds (then lowers) the vertical speed measured
    // by the autopilot's own IMU/barometer, tilt-compensated.
    const double v_target =
        mode_ == AutopilotMode::kFailsafeHold ? 0.0 : -config_.failsafe_descent_rate;
    const double cos_tilt = std::max(r(2, 2), 0.5);
    c = AttitudeThrustCommand{};
    c.thrust = nominal_.totalMass() *
               (nominal_.gravity + config_.failsafe_vertical_gain * (v_target - s.velocity.z())) /
               cos_tilt;
    clampToEnvelope(c);
  }

  if (c.thrust <= 0.0) {
    setpoints_.setZero();  // motors off
    return entered_failsafe;
  }

  // Roll/pitch: geometric attitude error against R_d = Rz(yaw) Ry(pitch) Rx(roll) at the
  // current yaw; yaw: rate loop. Torque through the nominal inertia, plus omega x J omega.
  const double yaw = model::yawFromQuaternion(s.orientation);
  const Eigen::Matrix3d rd =
      model::quaternionFromRollPitchYaw(c.roll, c.pitch, yaw).toRotationMatrix();
  const Eigen::Matrix3d e = rd.transpose() * r - r.transpose() * rd;
  const Eigen::Vector3d e_r = 0.5 * Eigen::Vector3d(e(2, 1), e(0, 2), e(1, 0));
  const Eigen::Vector3d& w = s.angular_velocity;
  const double wn = config_.attitude_frequency;
  const double kp = wn * wn;
  const double kd = 2.0 * config_.attitude_damping * wn;
  const Eigen::Vector3d alpha(-kp * e_r.x() - kd * w.x(), -kp * e_r.y() - kd * w.y(),
                              config_.yaw_rate_gain * (c.yaw_rate - w.z()));
  const Eigen::Vector3d& j = nominal_.inertia;
  const Eigen::Vector3d torque = j.cwiseProduct(alpha) + w.cross(j.cwiseProduct(w));
  setpoints_ = mix(model::RotorWrench(torque.x(), torque.y(), torque.z(), c.thrust));
  return entered_failsafe;
}

void Autopilot::save(CheckpointWriter& w) const {
  w.section("autopilot");
  w.pod(command_.roll);
  w.pod(command_.pitch);
  w.pod(command_.yaw_rate);
  w.pod(command_.thrust);
  w.pod(last_stamp_);
  w.pod(failsafe_start_);
  w.enumeration(mode_);
  w.matrix(setpoints_);
}

void Autopilot::restore(CheckpointReader& r) {
  r.section("autopilot");
  AttitudeThrustCommand c;
  c.roll = r.finite();
  c.pitch = r.finite();
  c.yaw_rate = r.finite();
  c.thrust = r.finite();
  const double last_stamp = r.finite();
  const double failsafe_start = r.finite();
  const auto mode = r.enumeration<AutopilotMode>(3);
  model::RotorVector setpoints;
  r.matrix(setpoints);
  if (!setpoints.allFinite()) r.fail("non-finite rotor speed set point");
  command_ = c;
  last_stamp_ = last_stamp;
  failsafe_start_ = failsafe_start;
  mode_ = mode;
  setpoints_ = setpoints;
}

}  // namespace passive_force_control::sim
