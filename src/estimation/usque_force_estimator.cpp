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

// Cholesky factor L (lower, L L' = scale A) of a small fixed-size SPD matrix, left-looking by
// columns so that every inner loop is a contiguous column update. Eigen's LLT runs its blocked
// path (dynamic-size TRSM and GEMM kernels) from 16 x 16 up, which cost more than the
// arithmetic here. Returns false on a pivot that is not > 0 (as Eigen's LLT: not positive
// definite); only the lower triangle of `l` is written, and only that of `a` read (scaled
// there, not as a whole copy of `a`).
template <int N>
bool choleskyLower(const Eigen::Matrix<double, N, N>& a, double scale,
                   Eigen::Matrix<double, N, N>* l) {
  Eigen::Matrix<double, N, N>& m = *l;
  for (int j = 0; j < N; ++j) {
    double v[N];
    for (int i = j; i < N; ++i) v[i] = scale * a(i, j);
    for (int k = 0; k < j; ++k) {
      const double ljk = m(j, k);
      for (int i = j; i < N; ++i) v[i] -= m(i, k) * ljk;
    }
    if (!(v[j] > 0.0)) return false;
    const double d = std::sqrt(v[j]);
    const double inv = 1.0 / d;
    m(j, j) = d;
    for (int i = j + 1; i < N; ++i) m(i, j) = v[i] * inv;
  }
  return true;
}

// G = B (L L')^-1 for a row block B (R x N), i.e. the Kalman gain P H' S^-1 from P H' and the
// Cholesky factor of S, by column operations only: Y L' = B forward, then G L = Y backward.
template <int R, int N>
void solveRightCholesky(const Eigen::Matrix<double, N, N>& l, Eigen::Matrix<double, R, N>* g) {
  Eigen::Matrix<double, R, N>& y = *g;
  for (int j = 0; j < N; ++j) {
    for (int k = 0; k < j; ++k) y.col(j) -= l(j, k) * y.col(k);
    y.col(j) *= 1.0 / l(j, j);
  }
  for (int j = N - 1; j >= 0; --j) {
    for (int k = j + 1; k < N; ++k) y.col(j) -= l(k, j) * y.col(k);
    y.col(j) *= 1.0 / l(j, j);
  }
}

// Rows >= R0 of columns [C0, C1) of W D' for W, D with kCols columns (the sigma points; the
// measurement's dimensions): each output column is accumulated in registers (column axpys of
// fixed length), where Eigen's lazy product walks W along its rows one scalar at a time. The
// sum over j runs in ascending order whatever the block.
template <int R0, int C0, int C1, int N, int kCols, typename WMatrix>
void accumulateOuter(const WMatrix& w, const Eigen::Matrix<double, N, kCols>& d,
                     Eigen::Matrix<double, N, N>* out) {
  for (int c = C0; c < C1; ++c) {
    double acc[N - R0] = {};
    for (int j = 0; j < kCols; ++j) {
      const double wc = w(c, j);
      const double* dj = d.data() + j * N + R0;
      for (int i = 0; i < N - R0; ++i) acc[i] += wc * dj[i];
    }
    for (int i = 0; i < N - R0; ++i) (*out)(R0 + i, c) = acc[i];
  }
}

// The lower triangle of W D' in blocks of 4 columns, each from its first diagonal row on.
template <int B, int N, int kCols, typename WMatrix>
void accumulateLowerOuter(const WMatrix& w, const Eigen::Matrix<double, N, kCols>& d,
                          Eigen::Matrix<double, N, N>* out) {
  static_assert(N % 4 == 0, "blocks of 4 columns");
  if constexpr (B < N) {
    accumulateOuter<B, B, B + 4>(w, d, out);
    accumulateLowerOuter<B + 4>(w, d, out);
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
  following_impact_ = false;
  covariance_ = initial_covariance_;
  rotor_head_ = -1;
  rotor_count_ = 0;
}

EstimateValidity UsqueForceEstimator::validity() const {
  if (!initialized_) return EstimateValidity::kUninitialized;
  if (rotor_speeds_stale_) return EstimateValidity::kStaleRotorSpeeds;
  const double force_var = covariance_.diagonal().segment<3>(kForce).maxCoeff();
  const double torque_var = covariance_(kTorque, kTorque);
  // After an impact the force covariance is above the bound because the impact step was added
  // on purpose: that estimate is the impact, and the collision check needs it now.
  const bool force_converging =
      force_var > params_.valid_force_std * params_.valid_force_std && !following_impact_;
  if (force_converging || torque_var > params_.valid_torque_std * params_.valid_torque_std) {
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
  update(m, dt);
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
  following_impact_ = false;
  time_ = m.time;
  initialized_ = true;
}

void UsqueForceEstimator::inflateWrenchCovariance() {
  // Adding a non-negative diagonal keeps P positive definite. The inflated covariance is no
  // longer an impact's: the ordinary validity bound applies again.
  following_impact_ = false;
  const double f2 = params_.stale_force_std * params_.stale_force_std;
  const double t2 = params_.stale_torque_std * params_.stale_torque_std;
  for (int i = kForce; i < kForce + 3; ++i) {
    covariance_(i, i) += std::max(0.0, f2 - covariance_(i, i));
  }
  covariance_(kTorque, kTorque) += std::max(0.0, t2 - covariance_(kTorque, kTorque));
}

void UsqueForceEstimator::predict(double dt, const model::RotorVector& rotor_speeds) {
  // Cholesky square root of (n + lambda) P; on failure P is reset to P_0 and counted.
  // NaN off the pivots would pass the factorization: check finiteness first. Only the lower
  // triangle of sqrt_covariance_ is ever written; the upper one stays zero.
  if (!covariance_.allFinite() ||
      !choleskyLower<kErrorDim>(covariance_, sigma_scale_, &sqrt_covariance_)) {
    ++counters_.cholesky_failures;
    covariance_ = initial_covariance_;
    following_impact_ = false;
    choleskyLower<kErrorDim>(covariance_, sigma_scale_, &sqrt_covariance_);
  }
  const double decay = params_.force_model == ForceModel::kExponentialDecay
                           ? 1.0 - dt / params_.decay_time_constant  // eq. 13
                           : 1.0;                                    // eq. 12
  const double a = params_.mrp_a;

  // Sigma points of the error state around the mean (chi_0 = 0), mapped to full states and
  // propagated through the process model of eq. 10. The rotor-speed terms are the same for all
  // of them. Column c of the lower Cholesky factor perturbs only error-state rows >= c (its
  // upper triangle stays zero), so chi_{c+1} and chi_{c+1+n} leave the states before block c
  // at the mean's values, and the model's pieces that read only those states are chi_0's:
  // rotorForceWorld reads q, v (c >= kAngularVelocity); rateTorques and the attitude step read
  // q, omega (c >= kForce); the position step reads p, v (c >= kAttitude). The same values
  // through the same operations: identical to propagating every piece again.
  const model::RotorTerms rotor = dynamics_.rotorTerms(rotor_speeds);
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();  // chi_0, added as to every chi_j
  model::RigidBodyState mean_state;
  mean_state.position = body_.position + zero;
  mean_state.velocity = body_.velocity + zero;
  mean_state.orientation = body_.orientation * quaternionFromMrp(zero, a);
  mean_state.angular_velocity = body_.angular_velocity + zero;
  model::ExternalWrench mean_wrench;
  mean_wrench.force = wrench_.force + zero;
  mean_wrench.yaw_torque = wrench_.yaw_torque + 0.0;
  const Eigen::Vector3d mean_force_world = dynamics_.rotorForceWorld(mean_state, rotor);
  const model::RateTorques mean_rate = dynamics_.rateTorques(mean_state.angular_velocity, rotor);
  const model::RigidBodyState mean_next = dynamics_.step(mean_state, rotor, mean_wrench, dt);

  for (int j = 0; j < kSigmaCount; ++j) {
    auto col = sigma_errors_.col(j);
    if (j == 0) {
      col.segment<3>(kPosition) = mean_next.position;
      col.segment<3>(kVelocity) = mean_next.velocity;
      col.segment<3>(kAngularVelocity) = mean_next.angular_velocity;
      col.segment<3>(kForce) = decay * mean_wrench.force;
      col[kTorque] = decay * mean_wrench.yaw_torque;
      sigma_orientations_[0] = mean_next.orientation;
      continue;
    }
    const int c = (j - 1) % kErrorDim;  // the Cholesky column of chi_j
    ErrorVector delta;
    if (j <= kErrorDim) {
      delta = sqrt_covariance_.col(c);
    } else {
      delta = -sqrt_covariance_.col(c);
    }
    model::RigidBodyState s;
    s.position = body_.position + delta.segment<3>(kPosition);
    s.velocity = body_.velocity + delta.segment<3>(kVelocity);
    s.orientation = c >= kAngularVelocity
                        ? mean_state.orientation
                        : body_.orientation * quaternionFromMrp(delta.segment<3>(kAttitude), a);
    s.angular_velocity = body_.angular_velocity + delta.segment<3>(kAngularVelocity);
    model::ExternalWrench w;
    w.force = wrench_.force + delta.segment<3>(kForce);
    w.yaw_torque = wrench_.yaw_torque + delta[kTorque];

    // FireflyDynamics::step from its pieces, shared ones taken from chi_0.
    const model::StateDerivative d = dynamics_.derivative(
        rotor, c >= kAngularVelocity ? mean_force_world : dynamics_.rotorForceWorld(s, rotor),
        c >= kForce ? mean_rate : dynamics_.rateTorques(s.angular_velocity, rotor), w);
    col.segment<3>(kPosition) = c >= kAttitude
                                    ? mean_next.position
                                    : model::FireflyDynamics::euler(s.position, s.velocity, dt);
    col.segment<3>(kVelocity) =
        model::FireflyDynamics::euler(s.velocity, d.linear_acceleration, dt);
    col.segment<3>(kAngularVelocity) =
        model::FireflyDynamics::euler(s.angular_velocity, d.angular_acceleration, dt);
    col.segment<3>(kForce) = decay * w.force;
    col[kTorque] = decay * w.yaw_torque;
    sigma_orientations_[j] = c >= kForce
                                 ? mean_next.orientation
                                 : model::integrateBodyRate(s.orientation, s.angular_velocity, dt);
  }
  // Attitude errors relative to the propagated chi_0 (USQUE): e_j = MRP(q_0^-1 q_j).
  const Eigen::Quaterniond q_ref = sigma_orientations_[0];
  const Eigen::Quaterniond q_ref_inverse = q_ref.conjugate();
  // The sigma points of columns c >= kForce carry chi_0's propagated orientation itself: one
  // MRP, the same input for all of them.
  const Eigen::Vector3d shared_error = mrpFromQuaternion(q_ref_inverse * q_ref, a);
  sigma_errors_.col(0).segment<3>(kAttitude).setZero();
  for (int j = 1; j < kSigmaCount; ++j) {
    sigma_errors_.col(j).segment<3>(kAttitude) =
        (j - 1) % kErrorDim >= kForce
            ? shared_error
            : mrpFromQuaternion(q_ref_inverse * sigma_orientations_[j], a);
  }

  ErrorVector mean = weight_mean_0_ * sigma_errors_.col(0);
  for (int j = 1; j < kSigmaCount; ++j) mean += weight_i_ * sigma_errors_.col(j);

  // P = sum_j W_j (chi_j - mean)(chi_j - mean)' as one product of the deviation matrix.
  sigma_errors_.colwise() -= mean;
  weighted_deviations_.col(0) = weight_cov_0_ * sigma_errors_.col(0);
  weighted_deviations_.rightCols<kSigmaCount - 1>() =
      weight_i_ * sigma_errors_.rightCols<kSigmaCount - 1>();
  // P is symmetric: only its lower triangle is formed.
  accumulateLowerOuter<0>(weighted_deviations_, sigma_errors_, &covariance_);
  covariance_.diagonal() += dt * process_noise_density_;  // Q_k = diag(q) dt
  for (int j = 0; j < kErrorDim; ++j) {
    for (int i = j + 1; i < kErrorDim; ++i) covariance_(j, i) = covariance_(i, j);
  }

  body_.position = mean.segment<3>(kPosition);
  body_.velocity = mean.segment<3>(kVelocity);
  body_.orientation = q_ref;
  body_.angular_velocity = mean.segment<3>(kAngularVelocity);
  predicted_attitude_error_ = mean.segment<3>(kAttitude);
  wrench_.force = mean.segment<3>(kForce);
  wrench_.yaw_torque = mean[kTorque];
}

void UsqueForceEstimator::addImpactStep(double dt) {
  // F -> v -> p is linear (eq. 11: v' = a + F / m): a step dF at the interval's start moves
  // v by dF dt / m and p by dF dt^2 / (2 m). P += G Q G' with G = [dt^2/2m; dt/m; 0; 0; 1; 0].
  const double q = params_.impact_force_std * params_.impact_force_std;
  const double g_v = dt / dynamics_.parameters().totalMass();
  const double g_p = 0.5 * dt * g_v;
  for (int axis = 0; axis < 2; ++axis) {
    const int rows[3] = {kPosition + axis, kVelocity + axis, kForce + axis};
    const double g[3] = {g_p, g_v, 1.0};
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) covariance_(rows[i], rows[j]) += q * g[i] * g[j];
    }
  }
}

void UsqueForceEstimator::update(const OdometryMeasurement& m, double dt) {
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
  if (params_.impact_gate > 0.0) {
    // Squared Mahalanobis distance of the horizontal velocity innovation (2 x 2 inverse).
    const Eigen::Matrix2d s_h = s.block<2, 2>(kVelocity, kVelocity);
    const Eigen::Vector2d nu = innovation.segment<2>(kVelocity);
    const double det = s_h(0, 0) * s_h(1, 1) - s_h(0, 1) * s_h(1, 0);
    const double d2 =
        (s_h(1, 1) * nu[0] * nu[0] - 2.0 * s_h(0, 1) * nu[0] * nu[1] + s_h(0, 0) * nu[1] * nu[1]) /
        det;
    if (det > 0.0 && d2 > params_.impact_gate) {
      ++counters_.impacts;
      following_impact_ = true;
      addImpactStep(dt);
      s = covariance_.topLeftCorner<kMeasurementDim, kMeasurementDim>();
      s.diagonal() += measurement_variance_;
    }
  }
  Eigen::Matrix<double, kMeasurementDim, kMeasurementDim> s_sqrt;
  if (!choleskyLower<kMeasurementDim>(s, 1.0, &s_sqrt)) {
    ++counters_.innovation_failures;
    covariance_ = initial_covariance_;
    following_impact_ = false;
    predicted_attitude_error_.setZero();
    return;
  }
  // P is symmetric, so P H' = (H P)' = the left columns of P.
  Eigen::Matrix<double, kErrorDim, kMeasurementDim> gain = covariance_.leftCols<kMeasurementDim>();
  solveRightCholesky<kErrorDim, kMeasurementDim>(s_sqrt, &gain);

  // Eq. 19, Joseph form: P = (I - K H) P (I - K H)' + K R K', with H = [I_12 0] exploited:
  // A = (I - K H) P = P - K P_top, then A (I - K H)' + K R K' = A - (A_left - K R) K'.
  // Of A only the left columns (all rows) and the lower triangle of the rest are used. P is
  // symmetric, so (K P_top)(i, c) = sum_k P(c, k) K(i, k) with P(c, k) from P's left columns.
  const Eigen::Map<const Eigen::Matrix<double, kErrorDim, kMeasurementDim>> p_left(
      covariance_.data());
  Covariance& i_kh_p = joseph_a_;
  accumulateOuter<0, 0, kMeasurementDim>(p_left, gain, &i_kh_p);
  accumulateOuter<kMeasurementDim, kMeasurementDim, kErrorDim>(p_left, gain, &i_kh_p);
  for (int c = 0; c < kErrorDim; ++c) {
    for (int i = c < kMeasurementDim ? 0 : kMeasurementDim; i < kErrorDim; ++i) {
      i_kh_p(i, c) = covariance_(i, c) - i_kh_p(i, c);
    }
  }
  const Eigen::Matrix<double, kErrorDim, kMeasurementDim> a_left_minus_kr =
      i_kh_p.leftCols<kMeasurementDim>() - gain * measurement_variance_.asDiagonal();
  // P+ is symmetric: only the lower triangle of (A_left - K R) K' is formed, and P+ = A - that
  // is written from the lower triangle by copy.
  accumulateLowerOuter<0>(gain, a_left_minus_kr, &joseph_product_);
  for (int j = 0; j < kErrorDim; ++j) {
    for (int i = j; i < kErrorDim; ++i) {
      covariance_(i, j) = covariance_(j, i) = i_kh_p(i, j) - joseph_product_(i, j);
    }
  }
  if (following_impact_ && covariance_.diagonal().segment<3>(kForce).maxCoeff() <=
                               params_.valid_force_std * params_.valid_force_std) {
    following_impact_ = false;  // converged again: the ordinary bound applies
  }

  // Eq. 20.
  const ErrorVector correction = gain.lazyProduct(innovation);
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
