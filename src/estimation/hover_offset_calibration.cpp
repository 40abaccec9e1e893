#include "passive_force_control/estimation/hover_offset_calibration.h"

#include <algorithm>
#include <cmath>

namespace passive_force_control::estimation {

namespace {
void requirePositive(double v, const std::string& key) {
  if (!(std::isfinite(v) && v > 0.0)) throw ParameterError(key, "must be finite and > 0");
}
}  // namespace

void HoverOffsetCalibrationParameters::validate(const std::string& key_prefix) const {
  requirePositive(hover_speed, key_prefix + "hover_speed");
  requirePositive(hover_rate, key_prefix + "hover_rate");
  requirePositive(max_offset_force, key_prefix + "max_offset_force");
  requirePositive(max_offset_torque, key_prefix + "max_offset_torque");
  if (!(std::isfinite(hover_time) && hover_time >= 0.0)) {
    throw ParameterError(key_prefix + "hover_time", "must be finite and >= 0");
  }
  requirePositive(duration, key_prefix + "duration");
}

HoverOffsetCalibrationParameters HoverOffsetCalibrationParameters::fromYaml(
    const ParameterReader& root) {
  HoverOffsetCalibrationParameters p;
  if (!root.has("offset_calibration")) return p;
  const ParameterReader r = root.child("offset_calibration");
  p.enabled = r.boolean("enabled", p.enabled);
  p.hover_speed = r.number("hover_speed", p.hover_speed);
  p.hover_rate = r.number("hover_rate", p.hover_rate);
  p.max_offset_force = r.number("max_offset_force", p.max_offset_force);
  p.max_offset_torque = r.number("max_offset_torque", p.max_offset_torque);
  p.hover_time = r.number("hover_time", p.hover_time);
  p.duration = r.number("duration", p.duration);
  p.validate(r.fullKey(""));
  return p;
}

HoverOffsetCalibration::HoverOffsetCalibration(const HoverOffsetCalibrationParameters& parameters)
    : p_(parameters), phase_(parameters.enabled ? Phase::kWaiting : Phase::kOff) {
  p_.validate();
}

void HoverOffsetCalibration::restart() {
  if (phase_ == Phase::kOff) return;
  phase_ = Phase::kWaiting;
  waiting_ = false;
  samples_ = 0;
  sum_.setZero();
  offset_.setZero();
}

bool HoverOffsetCalibration::hovering(const Eigen::Vector4d& wrench, bool valid,
                                      const Eigen::Vector3d& velocity,
                                      const Eigen::Vector3d& angular_velocity) const {
  return valid && wrench.allFinite() && velocity.norm() < p_.hover_speed &&
         angular_velocity.norm() < p_.hover_rate && wrench.head<3>().norm() < p_.max_offset_force &&
         std::abs(wrench[3]) < p_.max_offset_torque;
}

bool HoverOffsetCalibration::step(double t, const Eigen::Vector4d& wrench, bool valid,
                                  const Eigen::Vector3d& velocity,
                                  const Eigen::Vector3d& angular_velocity) {
  if (phase_ == Phase::kOff || phase_ == Phase::kDone || !std::isfinite(t)) return false;
  // A stamp going back (a restarted clock) starts the wait again.
  const bool steady = hovering(wrench, valid, velocity, angular_velocity) && t >= last_;
  last_ = t;
  if (!steady) {
    phase_ = Phase::kWaiting;
    waiting_ = false;
    samples_ = 0;
    sum_.setZero();
    return false;
  }
  if (phase_ == Phase::kWaiting) {
    if (!waiting_) {
      waiting_ = true;
      since_ = t;
    }
    if (t - since_ + 1e-9 < p_.hover_time) return false;
    phase_ = Phase::kAveraging;
    since_ = t;
    samples_ = 0;
    sum_.setZero();
  }
  sum_ += wrench;
  ++samples_;
  // T_avg spans `duration` of stamps: the samples at since_ .. since_ + duration.
  if (t - since_ + 1e-9 < p_.duration) return false;
  offset_ = sum_ / static_cast<double>(samples_);
  phase_ = Phase::kDone;
  return true;
}

double HoverOffsetCalibration::progress() const {
  if (phase_ != Phase::kAveraging) return phase_ == Phase::kDone ? 1.0 : 0.0;
  return std::min(1.0, (last_ - since_) / p_.duration);
}

const char* toString(HoverOffsetCalibration::Phase phase) {
  switch (phase) {
    case HoverOffsetCalibration::Phase::kOff:
      return "off";
    case HoverOffsetCalibration::Phase::kWaiting:
      return "waiting for a hover";
    case HoverOffsetCalibration::Phase::kAveraging:
      return "averaging";
    case HoverOffsetCalibration::Phase::kDone:
      return "calibrated";
  }
  return "unknown";
}

}  // namespace passive_force_control::estimation
