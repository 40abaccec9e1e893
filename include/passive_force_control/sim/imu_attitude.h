#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "passive_force_control/model/rigid_body_state.h"
#include "passive_force_control/sim/noise_source.h"
#include "passive_force_control/sim/world_config.h"

namespace passive_force_control::sim {

class CheckpointWriter;
class CheckpointReader;

/// The autopilot's attitude estimate as on a real flight controller: a gyro (white noise,
/// a random-walk bias) integrated at 1 kHz and pulled towards a noisy absolute attitude
/// reference (accelerometer tilt + heading) by a complementary filter with time constant
/// tau. Its steady error is about bias * tau; its rate output carries the gyro's bias and
/// noise. Disabled (ImuConfig::enabled false) it returns the true attitude and rate.
class ImuAttitude {
 public:
  ImuAttitude(const ImuConfig& config, double dt, NoiseSource noise);

  /// Starts at the true attitude (the filter has converged on the ground before take-off).
  void reset(const Eigen::Quaterniond& true_attitude);
  /// One 1 kHz update with the true state; returns the state the autopilot sees: the true
  /// position and velocity (it does not use them but the failsafe's vertical speed), the
  /// estimated attitude and the measured body rate.
  const model::RigidBodyState& update(const model::RigidBodyState& truth);

  const Eigen::Quaterniond& attitude() const { return seen_.orientation; }
  const Eigen::Vector3d& gyroBias() const { return bias_; }

  /// The bias, the state it last returned and its noise stream (config and dt come from the
  /// constructor). restore() keeps the state if the stored one is refused.
  void save(CheckpointWriter& w) const;
  void restore(CheckpointReader& r);

 private:
  ImuConfig config_;
  double dt_;
  NoiseSource noise_;
  Eigen::Vector3d bias_ = Eigen::Vector3d::Zero();
  model::RigidBodyState seen_;
};

}  // namespace passive_force_control::sim
