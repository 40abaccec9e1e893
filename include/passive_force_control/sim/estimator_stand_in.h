#pragma once

#include <limits>
#include <vector>

#include "passive_force_control/model/rigid_body_state.h"
#include "passive_force_control/sim/ground_truth.h"
#include "passive_force_control/sim/noise_source.h"
#include "passive_force_control/sim/world_config.h"

namespace passive_force_control::sim {

class CheckpointWriter;
class CheckpointReader;

/// Stands in for the vehicle's state estimation (motion capture or visual-inertial odometry):
/// the true state `latency` ago, with white noise on every component and, for VI, a slowly
/// drifting position and yaw offset (random walks), a correlated position error whose time
/// derivative is the velocity error (second-order Gauss-Markov), a correlated attitude error
/// (first-order Gauss-Markov) and, optionally, relocalisation jumps of the offsets.
class EstimatorStandIn {
 public:
  EstimatorStandIn(const EstimatorConfig& config, double physics_period, NoiseSource noise);

  /// Clears the history: the state at `time` is what it was since forever.
  void reset(const model::RigidBodyState& truth, double time);
  /// Called once per physics step with the state after it.
  void record(const model::RigidBodyState& truth, double time);
  /// Draws this control step's noise (advancing the drift by `dt`) and forms the estimate.
  void sample(double dt);

  const StateEstimate& estimate() const { return estimate_; }
  /// A fault's offset of the position output (odometry_jump), added from the next sample on.
  void setFaultOffset(const Eigen::Vector3d& offset) { fault_offset_ = offset; }

  /// Everything that evolves: the delay line, the drifts and correlated errors, their cached
  /// discretisation, the jump count, the fault offset, the estimate and the noise stream.
  /// restore() refuses a delay line of another length (another latency) and keeps its state
  /// if the stored one is refused.
  void save(CheckpointWriter& w) const;
  void restore(CheckpointReader& r);

 private:
  struct Sample {
    model::RigidBodyState state;
    double time = 0.0;
  };
  void updateVelocityErrorDiscretisation(double dt);

  EstimatorConfig config_;
  NoiseSource noise_;
  std::vector<Sample> history_;  // ring buffer, latency / physics period + 1 entries
  std::size_t newest_ = 0;
  Eigen::Vector3d position_offset_ = Eigen::Vector3d::Zero();
  double yaw_offset_ = 0.0;
  Eigen::Vector3d position_error_ = Eigen::Vector3d::Zero();  // world, second-order Gauss-Markov
  Eigen::Vector3d velocity_error_ = Eigen::Vector3d::Zero();  // its time derivative
  Eigen::Vector3d attitude_error_ = Eigen::Vector3d::Zero();  // body rotation vector
  // Exact discretisation of the velocity error for velocity_error_dt_ (NaN: not yet made).
  double velocity_error_dt_ = std::numeric_limits<double>::quiet_NaN();
  Eigen::Matrix2d velocity_error_transition_ = Eigen::Matrix2d::Zero();
  Eigen::Matrix2d velocity_error_root_ = Eigen::Matrix2d::Zero();
  bool errors_started_ = false;  // the Gauss-Markov states start from their stationary law
  std::uint64_t jumps_ = 0;
  Eigen::Vector3d fault_offset_ = Eigen::Vector3d::Zero();
  StateEstimate estimate_;

 public:
  std::uint64_t relocalisationJumps() const { return jumps_; }
};

}  // namespace passive_force_control::sim
