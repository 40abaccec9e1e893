#pragma once

#include <Eigen/Core>
#include <string>

#include "passive_force_control/model/parameter_reader.h"

namespace passive_force_control::estimation {

/// `offset_calibration:` of force_estimator.yaml. The paper's offset removal (V-C: the mean
/// estimate over T_avg while hovering is subtracted) done by the estimator itself, for a vehicle
/// that flies without the admittance FSM (which otherwise does it): model mismatch (mass, thrust
/// constant, attitude bias) shows up as a constant wrench in hover.
struct HoverOffsetCalibrationParameters {
  bool enabled = false;
  double hover_speed = 0.15;       // m/s: |v| below this counts as hovering
  double hover_rate = 1.0;         // rad/s: |omega| below this counts as hovering
  double max_offset_force = 3.0;   // N: a larger |F| is a load or a contact, not a model error
  double max_offset_torque = 0.3;  // N m, same for |tau_z|
  double hover_time = 1.0;         // s hovering before the averaging starts
  double duration = 2.0;           // T_avg, s of averaging

  /// Throws ParameterError naming `key_prefix` + the key.
  void validate(const std::string& key_prefix = "") const;
  /// Reads `offset_calibration:` if the root has it; missing keys keep their defaults.
  static HoverOffsetCalibrationParameters fromYaml(const ParameterReader& root);
};

/// Waits for a steady hover (every condition held for hover_time), averages the valid wrench
/// estimate for T_avg and from then on subtracts it. Any condition broken while waiting or
/// averaging starts the wait again: a pull during the calibration is not averaged in. Runs
/// once per start (or restart()); times are the estimate's stamps, so it is deterministic.
class HoverOffsetCalibration {
 public:
  enum class Phase { kOff, kWaiting, kAveraging, kDone };

  explicit HoverOffsetCalibration(const HoverOffsetCalibrationParameters& parameters);

  /// One fused estimate at stamp t: wrench [F_x, F_y, F_z, tau_z] (world force), the vehicle's
  /// velocity (world) and body rates. Returns true on the step that completed the calibration.
  bool step(double t, const Eigen::Vector4d& wrench, bool valid, const Eigen::Vector3d& velocity,
            const Eigen::Vector3d& angular_velocity);
  /// Drops the offset and waits for the next hover.
  void restart();

  Phase phase() const { return phase_; }
  bool calibrated() const { return phase_ == Phase::kDone; }
  /// Zero until a calibration completed.
  const Eigen::Vector4d& offset() const { return offset_; }
  Eigen::Vector4d corrected(const Eigen::Vector4d& wrench) const { return wrench - offset_; }
  /// Fraction of T_avg averaged so far (0 unless averaging).
  double progress() const;

 private:
  bool hovering(const Eigen::Vector4d& wrench, bool valid, const Eigen::Vector3d& velocity,
                const Eigen::Vector3d& angular_velocity) const;

  HoverOffsetCalibrationParameters p_;
  Phase phase_;
  bool waiting_ = false;  // a steady hover has begun (since_ holds its first stamp)
  double since_ = 0.0;    // stamp at which the current wait / averaging began
  double last_ = 0.0;
  Eigen::Vector4d sum_ = Eigen::Vector4d::Zero();
  long samples_ = 0;
  Eigen::Vector4d offset_ = Eigen::Vector4d::Zero();
};

const char* toString(HoverOffsetCalibration::Phase phase);

}  // namespace passive_force_control::estimation
