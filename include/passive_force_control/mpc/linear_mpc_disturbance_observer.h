#pragma once

#include <Eigen/Core>

namespace passive_force_control::mpc {

/// Offset-free MPC's disturbance estimate: the acceleration (world frame, m/s^2) that the
/// prediction model does not explain, d <- d + alpha (a_measured - a_model - d), a first-order
/// low-pass (time constant tau) of the residual between the measured velocity change and the
/// acceleration the model predicted for that interval. Because a_model is the MPC's own linear
/// model, d absorbs external forces and every model error (mass, thrust constant, small-angle
/// gain), which is what makes the tracking offset-free.
class MpcDisturbanceObserver {
 public:
  MpcDisturbanceObserver(double time_constant, double max_accel);

  /// Closes the interval since the last call with the velocity measured at `time`. Gaps
  /// beyond 0.2 s or time going backwards restart the differencing without touching the
  /// estimate; non-finite input is ignored.
  void correct(double time, const Eigen::Vector3d& velocity);
  /// What the model (without this estimate) predicts for the interval that starts now.
  void predict(const Eigen::Vector3d& model_accel);
  /// Moves `delta` into the estimate (clamped): the bumpless transfer when a part of the
  /// disturbance becomes known (delta = -known) or stops being known (delta = +known), so the
  /// total the MPC uses does not jump. Non-finite input is ignored.
  void shift(const Eigen::Vector3d& delta);
  void reset();

  const Eigen::Vector3d& estimate() const { return estimate_; }

 private:
  double time_constant_;
  double max_accel_;
  double max_gap_ = 0.2;
  bool has_previous_ = false;
  bool has_model_ = false;
  double previous_time_ = 0.0;
  Eigen::Vector3d previous_velocity_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d previous_model_accel_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d estimate_ = Eigen::Vector3d::Zero();
};

}  // namespace passive_force_control::mpc
