#include "passive_force_control/estimation/usque_force_estimator.h"

#include <algorithm>
#include <cmath>

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::estimation {

namespace {

using model::mrpFromQuaternion;
using model::quaternionFromMrp;

template <typename Vector>
void setBlocks(Vector& v, const StateBlockValues& b, bool squared, bool with_wrench) {
  const auto f = [squared](double x) { return squared ? x * x : x; };
  v.template segment<3>(UsqueForceEstimator::kPosition).setConstant(f(b.position));
  v.template segment<3>(UsqueForceEstimator::kVelocity).setConstant(f(b.velocity));
  v.template segment<3>(UsqueForceEstimator::kAttitude).setConstant(f(b.attitude));
  v.template segment<3>(UsqueForceEstimator::kAngularVelocity).setConstant(f(b.angular_velocity));
  if (with_wrench) {
    v.template segment<3>(UsqueForceEstimator::kForce).setConstant(f(b.force));
    v[UsqueForceEstimator::kTorque] = f(b.torque);
  }
}

}  // namespace

UsqueForceEstimator::UsqueForceEstimator(const model::FireflyParameters& vehicle,
                                         const ForceEstimatorParameters& params)
    : dynamics_(vehicle), params_(params), checker_(params, vehicle.max_rotor_speed) {
  vehicle.validate();
  params_.validate();
  // Scaled unscented transform: lambda = alpha^2 (n + kappa) - n.
  constexpr double n = kErrorDim;
  const double lambda = params_.alpha * params_.alpha * (n + params_.kappa) - n;
  sigma_scale_ = n + lambda;
  weight_mean_0_ = lambda / (n + lambda);
  weight_cov_0_ = weight_mean_0_ + (1.0 - params_.alpha * params_.alpha + params_.beta);
  weight_i_ = 1.0 / (2.0 * (n + lambda));

  ErrorVector initial_variance = ErrorVector::Zero();
  setBlocks(initial_variance, params_.initial_std, true, true);
  initial_covariance_ = initial_variance.asDiagonal();
  setBlocks(process_noise_density_, params_.process_noise_density, false, true);
  setBlocks(measurement_variance_, params_.measurement_std, true, false);  // eq. 17
  reset();
}

void UsqueForceEstimator::reset() {
  initialized_ = false;
  rotor_speeds_stale_ = true;
  time_ = 0.0;
  body_ = model::RigidBodyState{};
  wrench_ = model::ExternalWrench{};
  predicted_attitude_error_.setZero();
  covariance_ = initial_covariance_;
  rotor_head_ = -1;
  rotor_count_ = 0;
}

EstimateValidity UsqueForceEstimator::validity() const {
  if (!initialized_) return EstimateValidity::kUninitialized;
  if (rotor_speeds_stale_) return EstimateValidity::kStaleRotorSpeeds;
  const double force_var = covariance_.diagonal().segment<3>(kForce).maxCoeff();
  const double torque_var = covariance_(kTorque, kTorque);
  if (force_var > params_.valid_force_std * params_.valid_force_std ||
      torque_var > params_.valid_torque_std * params_.valid_torque_std) {
    return EstimateValidity::kConverging;
  }
  return EstimateValidity::kValid;
}

UsqueForceEstimator::WrenchCovariance UsqueForceEstimator::wrenchCovariance() const {
  return covariance_.block<4, 4>(kForce, kForce);
}

InputVerdict UsqueForceEstimator::addRotorSpeeds(double time, const model::RotorVector& speeds) {
  return addRotorSpeeds(time, speeds.data(), static_cast<std::size_t>(speeds.size()));
}

InputVerdict UsqueForceEstimator::addRotorSpeeds(double time, const double* speeds,
                                                 std::size_t count) {
  model::RotorVector checked;
  InputVerdict verdict = checker_.checkRotorSpeeds(time, speeds, count, checked);
  if (verdict == InputVerdict::kAccepted && rotor_count_ > 0 &&
      !(time > rotor_times_[rotor_head_])) {
    if (time < rotor_times_[rotor_head_] - params_.clock_reset_threshold) {
      // The clock restarted (simulation reset, driver restart): forget the old clock's samples.
      ++counters_.clock_resets;
      rotor_count_ = 0;
      rotor_head_ = -1;
    } else {
      verdict = InputVerdict::kStampNotIncreasing;
    }
  }
  switch (verdict) {
    case InputVerdict::kAccepted:
      break;
    case InputVerdict::kNonFinite:
      ++counters_.rotor_non_finite;
      return verdict;
    case InputVerdict::kWrongSize:
      ++counters_.rotor_wrong_size;
      return verdict;
    case InputVerdict::kOutOfRange:
      ++counters_.rotor_out_of_range;
      return verdict;
    default:
      ++counters_.rotor_stamp_rejected;
      return verdict;
  }
  rotor_head_ = (rotor_head_ + 1) % kRotorHistory;
  rotor_speeds_[rotor_head_] = checked;
  rotor_times_[rotor_head_] = time;
  rotor_count_ = std::min(rotor_count_ + 1, kRotorHistory);
  ++counters_.rotor_accepted;
  return verdict;
}

const model::RotorVector& UsqueForceEstimator::rotorSpeedsFor(double t0, double dt) const {
  const double t_mid = t0 + 0.5 * dt;
  int index = rotor_head_;
  for (int k = 0; k < rotor_count_; ++k) {
    index = (rotor_head_ - k + kRotorHistory) % kRotorHistory;
    if (rotor_times_[index] <= t_mid) return rotor_speeds_[index];
  }
  return rotor_speeds_[index];  // all newer than the interval: the oldest one we have
}

InputVerdict UsqueForceEstimator::addOdometry(OdometryMeasurement m) {
  const double norm_error = std::abs(m.orientation.norm() - 1.0);
  const InputVerdict verdict = checker_.checkOdometry(m);
  if (verdict == InputVerdict::kNonFinite) {
    ++counters_.odometry_non_finite;
    return verdict;
  }
  if (verdict == InputVerdict::kQuaternionNotUnit) {
    ++counters_.odometry_quaternion_rejected;
    return verdict;
  }
  if (initialized_ && !(m.time > time_)) {
    if (!(m.time < time_ - params_.clock_reset_threshold)) {
      ++counters_.odometry_stamp_rejected;
      return InputVerdict::kStampNotIncreasing;
    }
    // The clock restarted: start over from this measurement (and drop rotor samples of the
    // old clock, unless their stream already restarted).
    ++counters_.clock_resets;
    initialized_ = false;
    if (rotor_count_ > 0 && rotor_times_[rotor_head_] > m.time + params_.clock_reset_threshold) {
      rotor_count_ = 0;
      rotor_head_ = -1;
    }
  }
  if (norm_error > 1e-12) ++counters_.odometry_quaternion_normalized;
  if (rotor_count_ == 0) {
    ++counters_.odometry_without_rotor_speeds;  // nothing to predict with yet
    return InputVerdict::kAccepted;
  }
  ++counters_.odometry_accepted;
  rotor_speeds_stale_ = m.time - rotor_times_[rotor_head_] > params_.rotor_speed_timeout;

  if (!initialized_) {
    initialize(m);
    return verdict;
  }
  const double dt = m.time - time_;
  if (dt > params_.max_gap) {
    // Never one giant Euler step: restart the kinematic states from the measurement, keep the
    // wrench estimate but with P_0 (velocity and force covariance re-initialized).
    ++counters_.gap_resets;
    const model::ExternalWrench kept = wrench_;
    initialize(m);
    wrench_ = kept;
    return verdict;
  }
  predict(dt, rotorSpeedsFor(time_, dt));
  update(m);
  if (rotor_speeds_stale_) {
    // After the update, so that the published covariance shows it.
    ++counters_.stale_rotor_steps;
    inflateWrenchCovariance();
  }
  time_ = m.time;
  return verdict;
}

void UsqueForceEstimator::initialize(const OdometryMeasurement& m) {
  body_.position = m.position;
  body_.velocity = m.velocity;
  body_.orientation = m.orientation;
  body_.angular_velocity = m.angular_velocity;
  wrench_ = model::ExternalWrench{};
  predicted_attitude_error_.setZero();
  covariance_ = initial_covariance_;
  time_ = m.time;
  initialized_ = true;
}

void UsqueForceEstimator::inflateWrenchCovariance() {
  // Adding a non-negative diagonal keeps P positive definite.
  const double f2 = params_.stale_force_std * params_.stale_force_std;
  const double t2 = params_.stale_torque_std * params_.stale_torque_std;
  for (int i = kForce; i < kForce + 3; ++i) {
    covariance_(i, i) += std::max(0.0, f2 - covariance_(i, i));
  }
  covariance_(kTorque, kTorque) += std::max(0.0, t2 - covariance_(kTorque, kTorque));
}

void UsqueForceEstimator::predict(double dt, const model::RotorVector& rotor_speeds) {
  // Cholesky square root of (n + lambda) P; on failure P is reset to P_0 and counted.
  // Eigen's LLT does not see NaN (comparisons with NaN are false): check finiteness too.
  if (covariance_.allFinite()) llt_.compute(sigma_scale_ * covariance_);
  if (!covariance_.allFinite() || llt_.info() != Eigen::Success) {
    ++counters_.cholesky_failures;
    covariance_ = initial_covariance_;
    llt_.compute(sigma_scale_ * covariance_);
  }
  sqrt_covariance_ = llt_.matrixL();
  const double decay = params_.force_model == ForceModel::kExponentialDecay
                           ? 1.0 - dt / params_.decay_time_constant  // eq. 13
                           : 1.0;                                    // eq. 12
  const double a = params_.mrp_a;

  // Sigma points of the error state around the mean (chi_0 = 0), mapped to full states and
  // propagated through the process model of eq. 10.
  for (int j = 0; j < kSigmaCount; ++j) {
    ErrorVector delta;
    if (j == 0) {
      delta.setZero();
    } else if (j <= kErrorDim) {
      delta = sqrt_covariance_.col(j - 1);
    } else {
      delta = -sqrt_covariance_.col(j - 1 - kErrorDim);
    }
    model::RigidBodyState s;
    s.position = body_.position + delta.segment<3>(kPosition);
    s.velocity = body_.velocity + delta.segment<3>(kVelocity);
    s.orientation = body_.orientation * quaternionFromMrp(delta.segment<3>(kAttitude), a);
    s.angular_velocity = body_.angular_velocity + delta.segment<3>(kAngularVelocity);
    model::ExternalWrench w;
    w.force = wrench_.force + delta.segment<3>(kForce);
    w.yaw_torque = wrench_.yaw_torque + delta[kTorque];

    const model::RigidBodyState next = dynamics_.step(s, rotor_speeds, w, dt);
    auto col = sigma_errors_.col(j);
    col.segment<3>(kPosition) = next.position;
    col.segment<3>(kVelocity) = next.velocity;
    col.segment<3>(kAngularVelocity) = next.angular_velocity;
    col.segment<3>(kForce) = decay * w.force;
    col[kTorque] = decay * w.yaw_torque;
    sigma_orientations_[j] = next.orientation;
  }
  // Attitude errors relative to the propagated chi_0 (USQUE): e_j = MRP(q_0^-1 q_j).
  const Eigen::Quaterniond q_ref = sigma_orientations_[0];
  const Eigen::Quaterniond q_ref_inverse = q_ref.conjugate();
  for (int j = 0; j < kSigmaCount; ++j) {
    sigma_errors_.col(j).segment<3>(kAttitude) =
        j == 0 ? Eigen::Vector3d::Zero()
               : mrpFromQuaternion(q_ref_inverse * sigma_orientations_[j], a);
  }

  ErrorVector mean = weight_mean_0_ * sigma_errors_.col(0);
  for (int j = 1; j < kSigmaCount; ++j) mean += weight_i_ * sigma_errors_.col(j);

  // P = sum_j W_j (chi_j - mean)(chi_j - mean)' as one product of the deviation matrix.
  sigma_errors_.colwise() -= mean;
  weighted_deviations_.col(0) = weight_cov_0_ * sigma_errors_.col(0);
  weighted_deviations_.rightCols<kSigmaCount - 1>() =
      weight_i_ * sigma_errors_.rightCols<kSigmaCount - 1>();
  Covariance p;
  p.noalias() = weighted_deviations_.lazyProduct(sigma_errors_.transpose());  // small: no GEMM
  p.diagonal() += dt * process_noise_density_;                                // Q_k = diag(q) dt
  covariance_ = 0.5 * (p + p.transpose());

  body_.position = mean.segment<3>(kPosition);
  body_.velocity = mean.segment<3>(kVelocity);
  body_.orientation = q_ref;
  body_.angular_velocity = mean.segment<3>(kAngularVelocity);
  predicted_attitude_error_ = mean.segment<3>(kAttitude);
  wrench_.force = mean.segment<3>(kForce);
  wrench_.yaw_torque = mean[kTorque];
}

void UsqueForceEstimator::update(const OdometryMeasurement& m) {
  const double a = params_.mrp_a;
  // Innovation z - H s_bar^- (eq. 16, 20). Attitude: measured error relative to the reference
  // attitude of the error state (eq. 23), as an MRP (eq. 21).
  MeasurementVector innovation;
  innovation.segment<3>(kPosition) = m.position - body_.position;
  innovation.segment<3>(kVelocity) = m.velocity - body_.velocity;
  innovation.segment<3>(kAttitude) =
      mrpFromQuaternion(body_.orientation.conjugate() * m.orientation, a) -
      predicted_attitude_error_;
  innovation.segment<3>(kAngularVelocity) = m.angular_velocity - body_.angular_velocity;

  // Eq. 18: K = P H' (H P H' + R)^-1 with H = [I_12 0]; solved, not inverted.
  Eigen::Matrix<double, kMeasurementDim, kMeasurementDim> s =
      covariance_.topLeftCorner<kMeasurementDim, kMeasurementDim>();
  s.diagonal() += measurement_variance_;
  const Eigen::LLT<Eigen::Matrix<double, kMeasurementDim, kMeasurementDim>> s_llt(s);
  if (s_llt.info() != Eigen::Success) {
    ++counters_.innovation_failures;
    covariance_ = initial_covariance_;
    predicted_attitude_error_.setZero();
    return;
  }
  const Eigen::Matrix<double, kMeasurementDim, kErrorDim> gain_t =
      s_llt.solve(covariance_.topRows<kMeasurementDim>());
  const Eigen::Matrix<double, kErrorDim, kMeasurementDim> gain = gain_t.transpose();

  // Eq. 19, Joseph form: P = (I - K H) P (I - K H)' + K R K', with H = [I_12 0] exploited:
  // A = (I - K H) P = P - K P_top, then A (I - K H)' = A - A_left K'.
  Covariance i_kh_p = covariance_;
  i_kh_p.noalias() -= gain.lazyProduct(covariance_.topRows<kMeasurementDim>());
  Covariance p = i_kh_p;
  p.noalias() -= i_kh_p.leftCols<kMeasurementDim>().lazyProduct(gain_t);
  const Eigen::Matrix<double, kErrorDim, kMeasurementDim> gain_r =
      gain * measurement_variance_.asDiagonal();
  p.noalias() += gain_r.lazyProduct(gain_t);
  covariance_ = 0.5 * (p + p.transpose());

  // Eq. 20.
  const ErrorVector correction = gain * innovation;
  body_.position += correction.segment<3>(kPosition);
  body_.velocity += correction.segment<3>(kVelocity);
  body_.angular_velocity += correction.segment<3>(kAngularVelocity);
  wrench_.force += correction.segment<3>(kForce);
  wrench_.yaw_torque += correction[kTorque];
  // Eq. 22 and 24: q+ = q_ref * dq(e+); the error state is then reset to zero.
  const Eigen::Vector3d attitude_error =
      predicted_attitude_error_ + correction.segment<3>(kAttitude);
  body_.orientation = (body_.orientation * quaternionFromMrp(attitude_error, a)).normalized();
  predicted_attitude_error_.setZero();
}

}  // namespace passive_force_control::estimation
