#include "passive_force_control/mpc/linear_mpc_disturbance_observer.h"

#include <cmath>

namespace passive_force_control::mpc {

MpcDisturbanceObserver::MpcDisturbanceObserver(double time_constant, double max_accel)
    : time_constant_(time_constant), max_accel_(max_accel) {}

void MpcDisturbanceObserver::reset() {
  has_previous_ = false;
  has_model_ = false;
  estimate_.setZero();
}

void MpcDisturbanceObserver::correct(double time, const Eigen::Vector3d& velocity) {
  if (!velocity.allFinite() || !std::isfinite(time)) return;
  const double dt = time - previous_time_;
  if (has_previous_ && has_model_ && dt > 1e-6 && dt <= max_gap_) {
    const Eigen::Vector3d residual = (velocity - previous_velocity_) / dt - previous_model_accel_;
    const double alpha = dt / (time_constant_ + dt);
    estimate_ += alpha * (residual - estimate_);
    estimate_ = estimate_.cwiseMax(-max_accel_).cwiseMin(max_accel_);
  }
  previous_velocity_ = velocity;
  previous_time_ = time;
  has_previous_ = true;
  has_model_ = false;
}

void MpcDisturbanceObserver::shift(const Eigen::Vector3d& delta) {
  if (!delta.allFinite()) return;
  estimate_ = (estimate_ + delta).cwiseMax(-max_accel_).cwiseMin(max_accel_);
}

void MpcDisturbanceObserver::predict(const Eigen::Vector3d& model_accel) {
  if (!model_accel.allFinite() || !has_previous_) return;
  previous_model_accel_ = model_accel;
  has_model_ = true;
}

}  // namespace passive_force_control::mpc
