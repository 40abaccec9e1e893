#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstddef>

#include "passive_force_control/estimation/estimator_status.h"
#include "passive_force_control/estimation/force_estimator_parameters.h"
#include "passive_force_control/estimation/input_checker.h"
#include "passive_force_control/estimation/odometry_measurement.h"
#include "passive_force_control/model/firefly_dynamics.h"

namespace passive_force_control::estimation {

/// USQUE unscented Kalman filter (Crassidis & Markley 2003) for the external force (world
/// frame) and the external torque about z_B, paper section IV. State s = [p, v, q, omega,
/// F_ext, tau_ext] (eq. 11); error state s_bar = [p, v, e, omega, F_ext, tau_ext] (eq. 14)
/// with the attitude error e an MRP (eq. 21-22) of q_ref^-1 * q (body-frame error, so that
/// q = q_ref * dq(e) as in eq. 24). Fixed-size Eigen only: no heap allocation per step.
class UsqueForceEstimator {
 public:
  static constexpr int kErrorDim = 16;
  static constexpr int kMeasurementDim = 12;
  static constexpr int kSigmaCount = 2 * kErrorDim + 1;
  // Offsets of the blocks in the error state.
  static constexpr int kPosition = 0;
  static constexpr int kVelocity = 3;
  static constexpr int kAttitude = 6;
  static constexpr int kAngularVelocity = 9;
  static constexpr int kForce = 12;
  static constexpr int kTorque = 15;

  using ErrorVector = Eigen::Matrix<double, kErrorDim, 1>;
  using Covariance = Eigen::Matrix<double, kErrorDim, kErrorDim>;
  using MeasurementVector = Eigen::Matrix<double, kMeasurementDim, 1>;
  using WrenchCovariance = Eigen::Matrix4d;  // [F_x, F_y, F_z, tau_z]

  UsqueForceEstimator(const model::FireflyParameters& vehicle,
                      const ForceEstimatorParameters& params);

  /// Stores a rotor-speed sample (rad/s, rotor order of the model). Rejected samples change
  /// nothing but a counter.
  InputVerdict addRotorSpeeds(double time, const double* speeds, std::size_t count);
  InputVerdict addRotorSpeeds(double time, const model::RotorVector& speeds);

  /// Predicts from the previous odometry stamp to m.time with the rotor speeds held over that
  /// interval, then fuses m (eq. 16-20, 23-24). A gap above max_gap restarts the kinematic
  /// states from m instead of one long Euler step.
  InputVerdict addOdometry(OdometryMeasurement m);

  /// Forgets everything but the counters.
  void reset();

  bool initialized() const { return initialized_; }
  EstimateValidity validity() const;
  bool valid() const { return validity() == EstimateValidity::kValid; }
  /// Time of the last fused odometry [s].
  double time() const { return time_; }
  const model::RigidBodyState& bodyState() const { return body_; }
  const model::ExternalWrench& wrench() const { return wrench_; }
  const Covariance& covariance() const { return covariance_; }
  WrenchCovariance wrenchCovariance() const;
  const EstimatorCounters& counters() const { return counters_; }
  const ForceEstimatorParameters& parameters() const { return params_; }

  /// Replaces P (restoring a saved filter, fault injection in tests). A P that is not
  /// positive definite is caught by the next prediction's Cholesky and reset to P_0.
  void setCovariance(const Covariance& covariance) { covariance_ = covariance; }

 private:
  static constexpr int kRotorHistory = 32;

  void initialize(const OdometryMeasurement& m);
  void predict(double dt, const model::RotorVector& rotor_speeds);
  void update(const OdometryMeasurement& m, double dt);
  /// Adds a horizontal force step of std impact_force_std at the start of the last interval
  /// (dt) to P, through the translational kinematics it drives.
  void addImpactStep(double dt);
  void inflateWrenchCovariance();
  /// Zero-order hold: the newest sample stamped before the middle of [t0, t0 + dt].
  const model::RotorVector& rotorSpeedsFor(double t0, double dt) const;

  model::FireflyDynamics dynamics_;
  ForceEstimatorParameters params_;
  InputChecker checker_;

  // Unscented transform weights (scaled UT).
  double sigma_scale_ = 0.0;  // sqrt(n + lambda) is folded into the Cholesky argument
  double weight_mean_0_ = 0.0;
  double weight_cov_0_ = 0.0;
  double weight_i_ = 0.0;

  Covariance initial_covariance_ = Covariance::Zero();
  ErrorVector process_noise_density_ = ErrorVector::Zero();
  MeasurementVector measurement_variance_ = MeasurementVector::Zero();

  bool initialized_ = false;
  bool rotor_speeds_stale_ = true;
  bool following_impact_ = false;  // an impact step was added and P has not converged since
  double time_ = 0.0;
  model::RigidBodyState body_;
  model::ExternalWrench wrench_;
  /// Attitude error of the predicted mean relative to body_.orientation (nonzero only between
  /// predict and update).
  Eigen::Vector3d predicted_attitude_error_ = Eigen::Vector3d::Zero();
  Covariance covariance_ = Covariance::Zero();

  // Rotor-speed history (ring buffer).
  std::array<model::RotorVector, kRotorHistory> rotor_speeds_{};
  std::array<double, kRotorHistory> rotor_times_{};
  int rotor_head_ = -1;  // index of the newest sample
  int rotor_count_ = 0;

  // Work space of one prediction, kept as members so that nothing lives on the heap and the
  // large fixed-size blocks do not sit on the stack.
  // Lower Cholesky factor of (n + lambda) P. Its upper triangle is never written and stays
  // zero: predict() relies on it to share the mean sigma point's model pieces.
  Covariance sqrt_covariance_ = Covariance::Zero();
  Eigen::Matrix<double, kErrorDim, kSigmaCount> sigma_errors_;
  Eigen::Matrix<double, kErrorDim, kSigmaCount> weighted_deviations_;
  std::array<Eigen::Quaterniond, kSigmaCount> sigma_orientations_;
  // update()'s Joseph form: A = (I - K H) P (the entries used) and the lower triangle of
  // (A_left - K R) K'.
  Covariance joseph_a_ = Covariance::Zero();
  Covariance joseph_product_ = Covariance::Zero();

  EstimatorCounters counters_;
};

}  // namespace passive_force_control::estimation
