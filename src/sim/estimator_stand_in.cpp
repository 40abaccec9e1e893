#include "passive_force_control/sim/estimator_stand_in.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/sim/checkpoint_io.h"

namespace passive_force_control::sim {

EstimatorStandIn::EstimatorStandIn(const EstimatorConfig& config, double physics_period,
                                   NoiseSource noise)
    : config_(config),
      noise_(noise),
      history_(static_cast<std::size_t>(std::lround(config.latency / physics_period)) + 1) {}

void EstimatorStandIn::reset(const model::RigidBodyState& truth, double time) {
  for (Sample& s : history_) s = Sample{truth, time};
  newest_ = 0;
}

void EstimatorStandIn::record(const model::RigidBodyState& truth, double time) {
  newest_ = (newest_ + 1) % history_.size();
  history_[newest_] = Sample{truth, time};
}

void EstimatorStandIn::updateVelocityErrorDiscretisation(double dt) {
  // Constant for a constant dt: computed once, not per step (the same arithmetic, so the
  // same numbers).
  const double tau = config_.velocity_error_time_constant;
  const double sigma_v = config_.velocity_error;
  const double sigma_p = sigma_v * tau;
  const double w = 1.0 / tau;
  const double decay = std::exp(-w * dt);
  Eigen::Matrix2d transition;
  transition << 1.0 + w * dt, dt, -w * w * dt, 1.0 - w * dt;
  transition *= decay;
  const Eigen::Matrix2d stationary =
      Eigen::Vector2d(sigma_p * sigma_p, sigma_v * sigma_v).asDiagonal();
  const Eigen::Matrix2d innovation = stationary - transition * stationary * transition.transpose();
  velocity_error_transition_ = transition;
  velocity_error_root_ = innovation.llt().matrixL();
  velocity_error_dt_ = dt;
}

void EstimatorStandIn::sample(double dt) {
  // The oldest entry of the ring is `latency` old (or the initial state early on).
  const Sample& delayed = history_[(newest_ + 1) % history_.size()];
  const double sqrt_dt = std::sqrt(dt);
  position_offset_ += noise_.gaussian3(config_.position_drift * sqrt_dt);
  yaw_offset_ += noise_.gaussian(config_.yaw_drift * sqrt_dt);
  // First-order Gauss-Markov attitude error, discretised exactly: e <- a e + s sqrt(1 - a^2) w
  // with a = exp(-dt / tau), so that the stationary standard deviation is s for any dt; the
  // first sample draws from the stationary law (no warm-up transient).
  const double sigma_att = config_.attitude_error;
  if (sigma_att > 0.0) {
    if (!errors_started_) {
      attitude_error_ = noise_.gaussian3(sigma_att);
    } else {
      const double a = std::exp(-dt / config_.attitude_error_time_constant);
      attitude_error_ = a * attitude_error_ + noise_.gaussian3(sigma_att * std::sqrt(1.0 - a * a));
    }
  }
  // The velocity error is the time derivative of a position error: a VI system integrates its
  // velocity between image updates, and the updates pull the position back towards its
  // landmarks. The pair (e_p, e_v = de_p/dt) is a critically damped second-order Gauss-Markov
  // process, e_p'' + 2 w e_p' + w^2 e_p = white, w = 1/tau, with stationary covariance
  // diag(s_p^2, s_v^2), s_p = s_v tau. Exact discretisation: x <- F x + chol(P - F P F') w.
  const double sigma_v = config_.velocity_error;
  if (sigma_v > 0.0) {
    const double tau = config_.velocity_error_time_constant;
    const double sigma_p = sigma_v * tau;
    if (!errors_started_) {
      position_error_ = noise_.gaussian3(sigma_p);
      velocity_error_ = noise_.gaussian3(sigma_v);
    } else {
      if (dt != velocity_error_dt_) updateVelocityErrorDiscretisation(dt);
      for (int axis = 0; axis < 3; ++axis) {
        const Eigen::Vector2d x(position_error_[axis], velocity_error_[axis]);
        const Eigen::Vector2d next =
            velocity_error_transition_ * x +
            velocity_error_root_ * Eigen::Vector2d(noise_.gaussian(1.0), noise_.gaussian(1.0));
        position_error_[axis] = next[0];
        velocity_error_[axis] = next[1];
      }
    }
  }
  errors_started_ = true;
  // Relocalisation (loop closure): a Poisson process of jumps of the drifting offsets.
  if (config_.jump_rate > 0.0 && noise_.uniform() < 1.0 - std::exp(-config_.jump_rate * dt)) {
    position_offset_ += noise_.gaussian3(config_.jump_position);
    yaw_offset_ += noise_.gaussian(config_.jump_yaw);
    ++jumps_;
  }

  const model::RigidBodyState& s = delayed.state;
  estimate_.stamp = delayed.time;
  estimate_.position = s.position + position_offset_ + position_error_ + fault_offset_ +
                       noise_.gaussian3(config_.position_noise);
  estimate_.velocity = s.velocity + velocity_error_ + noise_.gaussian3(config_.velocity_noise);
  const Eigen::Quaterniond yaw_drift(Eigen::AngleAxisd(yaw_offset_, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond attitude_noise =
      model::quaternionFromRotationVector(noise_.gaussian3(config_.attitude_noise));
  const Eigen::Quaterniond attitude_error = model::quaternionFromRotationVector(attitude_error_);
  estimate_.orientation =
      (yaw_drift * s.orientation * attitude_error * attitude_noise).normalized();
  estimate_.angular_velocity = s.angular_velocity + noise_.gaussian3(config_.rate_noise);
}

void EstimatorStandIn::save(CheckpointWriter& w) const {
  w.section("estimator");
  w.pod<std::uint64_t>(history_.size());
  for (const Sample& s : history_) {
    saveState(w, s.state);
    w.pod(s.time);
  }
  w.pod<std::uint64_t>(newest_);
  w.matrix(position_offset_);
  w.pod(yaw_offset_);
  w.matrix(position_error_);
  w.matrix(velocity_error_);
  w.matrix(attitude_error_);
  w.pod(velocity_error_dt_);
  w.matrix(velocity_error_transition_);
  w.matrix(velocity_error_root_);
  w.boolean(errors_started_);
  w.pod(jumps_);
  w.matrix(fault_offset_);
  w.pod(estimate_.stamp);
  w.matrix(estimate_.position);
  w.matrix(estimate_.velocity);
  w.quaternion(estimate_.orientation);
  w.matrix(estimate_.angular_velocity);
  noise_.save(w);
}

void EstimatorStandIn::restore(CheckpointReader& r) {
  // Into a copy, assigned at the end: a refused checkpoint leaves this stand-in as it was.
  r.section("estimator");
  EstimatorStandIn x = *this;
  const auto length = r.pod<std::uint64_t>();
  if (length != history_.size()) {
    r.fail("delay line of " + std::to_string(length) + " samples, this world's has " +
           std::to_string(history_.size()) + " (another latency)");
  }
  for (Sample& s : x.history_) {
    restoreState(r, s.state);
    s.time = r.finite();
  }
  const auto newest = r.pod<std::uint64_t>();
  if (newest >= history_.size()) r.fail("delay line index out of range");
  x.newest_ = static_cast<std::size_t>(newest);
  r.matrix(x.position_offset_);
  x.yaw_offset_ = r.finite();
  r.matrix(x.position_error_);
  r.matrix(x.velocity_error_);
  r.matrix(x.attitude_error_);
  r.pod(x.velocity_error_dt_);  // NaN until the first discretisation
  r.matrix(x.velocity_error_transition_);
  r.matrix(x.velocity_error_root_);
  x.errors_started_ = r.boolean();
  r.pod(x.jumps_);
  r.matrix(x.fault_offset_);
  x.estimate_.stamp = r.finite();
  r.matrix(x.estimate_.position);
  r.matrix(x.estimate_.velocity);
  r.quaternion(x.estimate_.orientation);
  r.matrix(x.estimate_.angular_velocity);
  const bool finite = x.position_offset_.allFinite() && x.position_error_.allFinite() &&
                      x.velocity_error_.allFinite() && x.attitude_error_.allFinite() &&
                      x.velocity_error_transition_.allFinite() &&
                      x.velocity_error_root_.allFinite() && x.fault_offset_.allFinite() &&
                      x.estimate_.position.allFinite() && x.estimate_.velocity.allFinite() &&
                      x.estimate_.angular_velocity.allFinite() && !std::isinf(x.velocity_error_dt_);
  if (!finite) r.fail("non-finite estimator state");
  x.noise_.restore(r);
  *this = std::move(x);
}

}  // namespace passive_force_control::sim
