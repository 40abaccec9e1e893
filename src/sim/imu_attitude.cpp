#include "passive_force_control/sim/imu_attitude.h"

#include <cmath>

#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/sim/checkpoint_io.h"

namespace passive_force_control::sim {

ImuAttitude::ImuAttitude(const ImuConfig& config, double dt, NoiseSource noise)
    : config_(config), dt_(dt), noise_(noise) {
  config_.validate();
  if (config_.enabled) bias_ = noise_.gaussian3(config_.gyro_initial_bias);
}

void ImuAttitude::reset(const Eigen::Quaterniond& true_attitude) {
  seen_.orientation = true_attitude.normalized();
}

const model::RigidBodyState& ImuAttitude::update(const model::RigidBodyState& truth) {
  if (!config_.enabled) {
    seen_ = truth;
    return seen_;
  }
  // Gyro: continuous white noise of density N sampled at 1/dt has standard deviation
  // N / sqrt(dt); the bias walks with density B: B sqrt(dt) per step.
  bias_ += noise_.gaussian3(config_.gyro_bias_random_walk * std::sqrt(dt_));
  const Eigen::Vector3d gyro = truth.angular_velocity + bias_ +
                               noise_.gaussian3(config_.gyro_noise_density / std::sqrt(dt_));
  // Propagate with the gyro, then correct a fraction dt/tau of the way to the reference.
  Eigen::Quaterniond q = model::integrateBodyRate(seen_.orientation, gyro, dt_);
  const Eigen::Quaterniond reference =
      truth.orientation *
      model::quaternionFromRotationVector(noise_.gaussian3(config_.attitude_reference_noise));
  const Eigen::Vector3d error = model::rotationVectorFromQuaternion(q.conjugate() * reference);
  q = (q * model::quaternionFromRotationVector(error * (dt_ / config_.filter_time_constant)))
          .normalized();
  seen_.position = truth.position;
  seen_.velocity = truth.velocity;
  seen_.orientation = q;
  seen_.angular_velocity = gyro;
  return seen_;
}

void ImuAttitude::save(CheckpointWriter& w) const {
  w.section("imu");
  w.matrix(bias_);
  saveState(w, seen_);
  noise_.save(w);
}

void ImuAttitude::restore(CheckpointReader& r) {
  r.section("imu");
  Eigen::Vector3d bias;
  r.matrix(bias);
  if (!bias.allFinite()) r.fail("non-finite gyro bias");
  model::RigidBodyState seen;
  restoreState(r, seen);
  NoiseSource noise = noise_;
  noise.restore(r);
  bias_ = bias;
  seen_ = seen;
  noise_ = noise;
}

}  // namespace passive_force_control::sim
