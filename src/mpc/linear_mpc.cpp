#include "passive_force_control/mpc/linear_mpc.h"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::mpc {
namespace {

using namespace mpc_index;
constexpr int kNx = kMpcStateSize;
constexpr int kNu = kMpcInputSize;

Eigen::Matrix3d yawRotation(double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).matrix();
}

/// Infinite-horizon discrete Riccati solution by fixed-point iteration (converges for a
/// stabilizable pair; our model is controllable).
MpcStateMatrix solveDare(const MpcStateMatrix& a, const MpcInputMatrix& b, const MpcStateMatrix& q,
                         const Eigen::Matrix3d& r) {
  MpcStateMatrix p = q;
  for (int i = 0; i < 5000; ++i) {
    const Eigen::Matrix3d s = r + b.transpose() * p * b;
    const Eigen::Matrix<double, kNu, kNx> k = s.ldlt().solve(b.transpose() * p * a);
    MpcStateMatrix next = q + a.transpose() * p * (a - b * k);
    next = 0.5 * (next + next.transpose()).eval();
    const double change = (next - p).norm();
    p = next;
    if (change < 1e-10 * std::max(1.0, p.norm())) break;
  }
  return p;
}

}  // namespace

void AdmittanceCoupling::readModel(const ParameterReader& root) {
  const ParameterReader axes = root.child("admittance").child("axes");
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const ParameterReader a = axes.child(names[i]);
    virtual_mass[i] = a.positive("virtual_mass");
    damping[i] = a.nonNegative("damping");
    stiffness[i] = a.nonNegative("stiffness");
  }
}

LinearMpc::LinearMpc(const LinearMpcParameters& params, std::unique_ptr<LinearMpcQpSolver> solver)
    : params_(params),
      model_(LinearMpcModel::create(params, params.prediction_dt)),
      solver_(solver
                  ? std::move(solver)
                  : makeQpSolver(params.solver, params.warm_start, params.max_solver_iterations)),
      observer_(params.observer_time_constant, params.max_disturbance_accel),
      n_(params.horizon_steps) {
  params_.validate();
  q_.diagonal() << params.q_position, params.q_velocity, params.q_attitude;
  const Eigen::Matrix3d r = params.r_input.asDiagonal();
  terminal_weight_ = solveDare(model_.a, model_.b, q_, r);
  lqr_gain_ = (r + model_.b.transpose() * terminal_weight_ * model_.b)
                  .ldlt()
                  .solve(model_.b.transpose() * terminal_weight_ * model_.a);
  buildCondensedProblem();
  previous_input_ << 0.0, 0.0, params.hoverThrust();
  MpcReferencePoint origin;
  reference_ = MpcReferenceTrajectory(origin);
}

void LinearMpc::buildCondensedProblem() {
  const int nx = kNx * n_;
  const int nu = kNu * n_;
  phi_ = Eigen::MatrixXd::Zero(nx, kNx);
  gamma_ = Eigen::MatrixXd::Zero(nx, nu);
  s_ = Eigen::MatrixXd::Zero(nx, kNx);
  MpcStateMatrix a_power = MpcStateMatrix::Identity();  // A^k
  MpcStateMatrix a_sum = MpcStateMatrix::Zero();        // sum_{i<k} A^i
  for (int k = 0; k < n_; ++k) {
    a_sum += a_power;
    a_power = model_.a * a_power;
    phi_.block<kNx, kNx>(kNx * k, 0) = a_power;
    s_.block<kNx, kNx>(kNx * k, 0) = a_sum;
  }
  // Gamma(k, j) = A^{k-j} B for the state x_{k+1} and input u_j, j <= k.
  for (int k = 0; k < n_; ++k) {
    MpcInputMatrix block = model_.b;
    for (int j = k; j >= 0; --j) {
      gamma_.block<kNx, kNu>(kNx * k, kNu * j) = block;
      block = model_.a * block;
    }
  }
  Eigen::MatrixXd q_bar = Eigen::MatrixXd::Zero(nx, nx);
  for (int k = 0; k < n_; ++k) {
    q_bar.block<kNx, kNx>(kNx * k, kNx * k) = (k == n_ - 1) ? terminal_weight_ : q_;
  }
  r_bar_.resize(nu);
  Eigen::MatrixXd rate = Eigen::MatrixXd::Zero(nu, nu);  // D' Rd D
  rate_previous_ = Eigen::MatrixXd::Zero(nu, kNu);
  for (int j = 0; j < n_; ++j) {
    r_bar_.segment<kNu>(kNu * j) = params_.r_input;
    rate.block<kNu, kNu>(kNu * j, kNu * j) += params_.r_input_rate.asDiagonal();
    if (j + 1 < n_) {
      rate.block<kNu, kNu>(kNu * j, kNu * j) += params_.r_input_rate.asDiagonal();
      rate.block<kNu, kNu>(kNu * j, kNu * (j + 1)) -= params_.r_input_rate.asDiagonal();
      rate.block<kNu, kNu>(kNu * (j + 1), kNu * j) -= params_.r_input_rate.asDiagonal();
    }
  }
  rate_previous_.block<kNu, kNu>(0, 0) = params_.r_input_rate.asDiagonal();
  gradient_state_ = gamma_.transpose() * q_bar;
  hessian_ = gradient_state_ * gamma_ + rate;
  hessian_.diagonal() += r_bar_;
  hessian_ = 0.5 * (hessian_ + hessian_.transpose()).eval();

  lower_.resize(nu);
  upper_.resize(nu);
  for (int j = 0; j < n_; ++j) {
    lower_.segment<kNu>(kNu * j) << -params_.max_roll, -params_.max_pitch, params_.thrust_min;
    upper_.segment<kNu>(kNu * j) << params_.max_roll, params_.max_pitch, params_.thrust_max;
  }
  solver_->setup(hessian_, lower_, upper_);

  free_response_ = Eigen::VectorXd::Zero(nx);
  state_ref_ = Eigen::VectorXd::Zero(nx);
  predicted_ = Eigen::VectorXd::Zero(nx);
  input_ref_ = Eigen::VectorXd::Zero(nu);
  gradient_ = Eigen::VectorXd::Zero(nu);
  inputs_ = Eigen::VectorXd::Zero(nu);
  hessian_times_inputs_ = Eigen::VectorXd::Zero(nu);
  for (int j = 0; j < n_; ++j) inputs_[kNu * j + kThrust] = params_.hoverThrust();
  predicted_world_.assign(n_ + 1, Eigen::Vector3d::Zero());
  admittance_shift_.assign(n_ + 1, Eigen::Vector3d::Zero());
  admittance_rate_.assign(n_ + 1, Eigen::Vector3d::Zero());
  admittance_accel_.assign(n_ + 1, Eigen::Vector3d::Zero());
}

bool LinearMpc::setReference(const MpcReferencePoint& hold) {
  if (checkReference(
          hold, FlightVolume{Eigen::Vector3d::Constant(-1e9), Eigen::Vector3d::Constant(1e9)}) !=
      ReferenceCheck::kAccepted) {
    return false;
  }
  reference_.setHold(hold);  // in place: no allocation per reference message
  return true;
}

bool LinearMpc::setTrajectory(const MpcReferenceTrajectory& trajectory) {
  const FlightVolume everywhere{Eigen::Vector3d::Constant(-1e9), Eigen::Vector3d::Constant(1e9)};
  if (trajectory.check(everywhere) != ReferenceCheck::kAccepted) return false;
  reference_ = trajectory;
  return true;
}

void LinearMpc::setMeasuredForce(const Eigen::Vector3d& force_world, double time) {
  if (!force_world.allFinite() || !std::isfinite(time)) return;
  measured_force_ = force_world;
  measured_force_time_ = time;
}

bool LinearMpc::setAdmittanceState(const AdmittanceCoupling& state) {
  if (!state.force_offset.allFinite() || !state.offset_rate.allFinite() ||
      !std::isfinite(state.time)) {
    return false;
  }
  if (!state.offset.allFinite() || !state.admitted_force.allFinite() ||
      !state.virtual_mass.allFinite() || !state.damping.allFinite() ||
      !state.stiffness.allFinite() || (state.damping.array() < 0.0).any() ||
      (state.stiffness.array() < 0.0).any()) {
    return false;
  }
  admittance_ = state;
  for (int i = 0; i < 3; ++i) admittance_mask_[i] = state.axis_enabled[i] ? 1.0 : 0.0;
  has_admittance_ = true;
  Eigen::Matrix3d model;
  model << state.virtual_mass, state.damping, state.stiffness;
  if (model != admittance_model_) {
    // Exact zero-order hold of each axis: exp([[0 1 0]; [-k/m -c/m 1/m]; [0 0 0]] dt).
    admittance_model_ = model;
    for (int i = 0; i < 3; ++i) {
      const double m = state.virtual_mass[i];
      admittance_predicts_[i] = m > 0.0;
      if (!admittance_predicts_[i]) continue;
      Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
      c(0, 1) = 1.0;
      c(1, 0) = -state.stiffness[i] / m;
      c(1, 1) = -state.damping[i] / m;
      c(1, 2) = 1.0 / m;
      const Eigen::Matrix3d d = (c * params_.prediction_dt).exp();
      admittance_a_[i] = d.topLeftCorner<2, 2>();
      admittance_b_[i] = d.topRightCorner<2, 1>();
    }
  }
  return true;
}

void LinearMpc::predictAdmittance() {
  // The admittance's own prediction of its reference under the current force (held), relative
  // to the reference now: what a compliant reference does next, so the MPC does not lag it.
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector2d x(admittance_.offset[i], admittance_.offset_rate[i]);
    const double e0 = x[0];
    for (int k = 0; k <= n_; ++k) {
      const bool on = admittance_mask_[i] > 0.0 && admittance_predicts_[i];
      admittance_shift_[k][i] = on ? x[0] - e0 : 0.0;
      admittance_rate_[k][i] = on ? x[1] : 0.0;
      admittance_accel_[k][i] =
          on ? (admittance_.admitted_force[i] - admittance_.damping[i] * x[1] -
                admittance_.stiffness[i] * x[0]) /
                   admittance_.virtual_mass[i]
             : 0.0;
      if (on) x = admittance_a_[i] * x + admittance_b_[i] * admittance_.admitted_force[i];
    }
  }
}

void LinearMpc::reset() {
  observer_.reset();
  attitude_bias_.setZero();
  has_bias_sample_ = false;
  solver_->resetWarmStart();
  previous_input_ << 0.0, 0.0, params_.hoverThrust();
  disturbance_world_.setZero();
  known_split_ = KnownSplit();
  known_accel_.setZero();
}

MpcState LinearMpc::headingState(const model::RigidBodyState& state, double* yaw_out) {
  const Eigen::Vector3d rpy = model::rollPitchYawFromQuaternion(state.orientation);
  const Eigen::Matrix3d to_heading = yawRotation(rpy.z()).transpose();
  MpcState x;
  x << to_heading * state.position, to_heading * state.velocity, rpy.x(), rpy.y();
  if (yaw_out) *yaw_out = rpy.z();
  return x;
}

LinearMpc::KnownSplit LinearMpc::knownSplit(double time) const {
  KnownSplit split;
  const auto fresh = [&](double stamp) {
    const double age = time - stamp;
    return age >= -params_.external_wrench_timeout && age <= params_.external_wrench_timeout;
  };
  if (!fresh(measured_force_time_)) return split;  // stale wrench: the observer carries it all
  if (params_.disturbance_source == DisturbanceSource::kExternal) {
    split.active = true;
    split.mask.setOnes();
  } else if (params_.disturbance_source == DisturbanceSource::kObserver &&
             params_.admittance_known_force && has_admittance_ && admittance_.engaged &&
             fresh(admittance_.time)) {
    // The force the admittance complies with: compensated by the MPC as a known input, so the
    // vehicle tracks the admittance reference and compliance comes from that reference alone.
    split.active = admittance_mask_.any();
    split.mask = admittance_mask_;
    split.offset = admittance_.force_offset;
  }
  return split;
}

void LinearMpc::estimateDisturbance(const MpcState& x0, const Eigen::Vector3d& velocity,
                                    double time) {
  if (params_.disturbance_source == DisturbanceSource::kNone) {
    disturbance_world_.setZero();
    known_accel_.setZero();
    attitude_bias_.setZero();
    return;
  }
  observer_.correct(time, velocity);
  // Bumpless transfer: when the known part changes its structure (engaged, axes, offset,
  // staleness), what it stops or starts covering moves into or out of the observer, so the
  // total disturbance is continuous; the observer then converges to the new remainder.
  const KnownSplit split = knownSplit(time);
  if (!(split == known_split_)) {
    observer_.shift(known_split_.accel(measured_force_, params_.mass) -
                    split.accel(measured_force_, params_.mass));
    known_split_ = split;
  }
  known_accel_ = split.accel(measured_force_, params_.mass);
  // Input bias of the attitude loop (e.g. its true gain differs from the identified one): the
  // residual of the first-order model over the last control interval, phi = a phi_prev +
  // b (u_prev + bias), low-passed. Without it a gain error leaves a steady position offset
  // under a constant force, because the acceleration disturbance alone cannot explain it.
  const double dt = time - bias_time_;
  if (has_bias_sample_ && dt > 1e-6 && dt <= 0.2) {
    const AttitudeResponse* axes[2] = {&params_.roll, &params_.pitch};
    for (int i = 0; i < 2; ++i) {
      const double a = std::exp(-dt / axes[i]->time_constant);
      const double b = axes[i]->gain * (1.0 - a);
      const double predicted = a * bias_angles_[i] + b * (bias_inputs_[i] + attitude_bias_[i]);
      const double raw = attitude_bias_[i] + (x0[kRoll + i] - predicted) / b;
      const double alpha = dt / (params_.attitude_bias_time_constant + dt);
      attitude_bias_[i] += alpha * (raw - attitude_bias_[i]);
    }
    attitude_bias_ =
        attitude_bias_.cwiseMax(-params_.max_attitude_bias).cwiseMin(params_.max_attitude_bias);
  }
  disturbance_world_ = (known_accel_ + observer_.estimate())
                           .cwiseMax(-params_.max_disturbance_accel)
                           .cwiseMin(params_.max_disturbance_accel);
}

void LinearMpc::predictDisturbance(const MpcState& x0, double yaw, const MpcInput& u, double time) {
  if (params_.disturbance_source == DisturbanceSource::kNone) return;
  bias_angles_ << x0[kRoll], x0[kPitch];
  bias_inputs_ << u[kRollCmd], u[kPitchCmd];
  bias_time_ = time;
  has_bias_sample_ = std::isfinite(time) && bias_angles_.allFinite() && bias_inputs_.allFinite();
  // The observer learns what the linear model (with the known part) misses over the coming
  // interval; the residual includes the model's own small-angle and gain errors, so the
  // steady state is offset-free.
  const Eigen::Matrix3d to_world = yawRotation(yaw);
  Eigen::Vector3d accel_heading;
  accel_heading << params_.gravity * x0[kPitch], -params_.gravity * x0[kRoll],
      u[kThrust] / params_.mass - params_.gravity;
  accel_heading -= params_.linear_drag.cwiseProduct(x0.segment<3>(kVelocity));
  observer_.predict(to_world * accel_heading + known_accel_);
}

void LinearMpc::fillReferences(double time, double yaw) {
  const Eigen::Matrix3d to_heading = yawRotation(yaw).transpose();
  const Eigen::Vector3d d = to_heading * disturbance_world_;
  const double g = params_.gravity;
  const double max_roll_angle = params_.max_roll * params_.roll.gain;
  const double max_pitch_angle = params_.max_pitch * params_.pitch.gain;
  // While the admittance moves the reference (its force known), the reference follows the
  // admittance's model over the horizon (the pose stream carries no velocity).
  const bool compliant =
      known_split_.active && params_.disturbance_source == DisturbanceSource::kObserver;
  if (compliant) predictAdmittance();
  for (int k = 0; k <= n_; ++k) {
    const MpcReferencePoint r = reference_.sample(time + k * params_.prediction_dt);
    const Eigen::Vector3d p =
        to_heading * (compliant ? Eigen::Vector3d(r.position + admittance_shift_[k]) : r.position);
    const Eigen::Vector3d v =
        to_heading * (compliant ? Eigen::Vector3d(r.velocity + admittance_rate_[k]) : r.velocity);
    const Eigen::Vector3d a =
        to_heading *
        (compliant ? Eigen::Vector3d(r.acceleration + admittance_accel_[k]) : r.acceleration);
    // Steady-state input that makes the reference acceleration against drag and disturbance.
    const Eigen::Vector3d need = a + params_.linear_drag.cwiseProduct(v) - d;
    const double pitch = std::clamp(need.x() / g, -max_pitch_angle, max_pitch_angle);
    const double roll = std::clamp(-need.y() / g, -max_roll_angle, max_roll_angle);
    const double thrust =
        std::clamp(params_.mass * (need.z() + g), params_.thrust_min, params_.thrust_max);
    if (k > 0) {
      state_ref_.segment<kNx>(kNx * (k - 1)) << p, v, roll, pitch;
    }
    if (k < n_) {
      input_ref_.segment<kNu>(kNu * k) << roll / params_.roll.gain - attitude_bias_[0],
          pitch / params_.pitch.gain - attitude_bias_[1], thrust;
    }
  }
}

MpcInput LinearMpc::fallbackInput(const MpcState& x0) const {
  // Saturated LQR around the first reference sample.
  const MpcState error = x0 - state_ref_.segment<kNx>(0);
  MpcInput u = input_ref_.segment<kNu>(0) - lqr_gain_ * error;
  u = u.cwiseMax(lower_.segment<kNu>(0)).cwiseMin(upper_.segment<kNu>(0));
  return u;
}

AttitudeThrustCommand LinearMpc::computeCommand(const model::RigidBodyState& state, double time) {
  double yaw = 0.0;
  const MpcState x0 = headingState(state, &yaw);
  estimateDisturbance(x0, state.velocity, time);
  fillReferences(time, yaw);

  const Eigen::Vector3d d_heading = yawRotation(yaw).transpose() * disturbance_world_;
  const Eigen::Vector3d w = d_heading - params_.gravity * Eigen::Vector3d::UnitZ();
  MpcState affine = model_.e * w;
  affine.noalias() += model_.b.leftCols<2>() * attitude_bias_;
  free_response_.noalias() = phi_ * x0;
  free_response_.noalias() += s_ * affine;
  predicted_ = free_response_ - state_ref_;  // reused as a buffer for the tracking error
  gradient_.noalias() = gradient_state_ * predicted_;
  gradient_ -= r_bar_.cwiseProduct(input_ref_);
  gradient_.noalias() -= rate_previous_ * previous_input_;

  const QpSolveResult result = solver_->solve(gradient_, inputs_);
  info_.solved = result.success && inputs_.allFinite();
  info_.iterations = result.iterations;
  MpcInput u;
  if (info_.solved) {
    info_.fallback = false;
    u = inputs_.segment<kNu>(0);
    hessian_times_inputs_.noalias() = hessian_ * inputs_;
    info_.cost = 0.5 * inputs_.dot(hessian_times_inputs_) + gradient_.dot(inputs_);
  } else {
    info_.fallback = true;
    ++fallback_count_;
    solver_->resetWarmStart();
    u = fallbackInput(x0);
    for (int j = 0; j < n_; ++j) inputs_.segment<kNu>(kNu * j) = u;
    info_.cost = 0.0;
  }

  // Predicted trajectory (world) for rviz and tests.
  predicted_.noalias() = free_response_;
  predicted_.noalias() += gamma_ * inputs_;
  const Eigen::Matrix3d to_world = yawRotation(yaw);
  predicted_world_[0] = state.position;
  for (int k = 0; k < n_; ++k) {
    predicted_world_[k + 1] = to_world * predicted_.segment<3>(kNx * k + kPosition);
  }

  previous_input_ = u;
  predictDisturbance(x0, yaw, u, time);
  AttitudeThrustCommand cmd;
  cmd.roll = u[kRollCmd];
  cmd.pitch = u[kPitchCmd];
  // The linear model takes vertical thrust; tilt it back to the collective (Kamel et al.).
  const double tilt = std::max(std::cos(x0[kRoll]) * std::cos(x0[kPitch]), 0.5);
  cmd.thrust = std::clamp(u[kThrust] / tilt, params_.thrust_min, params_.thrust_max);
  const double yaw_ref = reference_.sample(time).yaw;
  cmd.yaw_rate = std::clamp(params_.yaw_gain * model::wrapAngle(yaw_ref - yaw),
                            -params_.max_yaw_rate, params_.max_yaw_rate);
  return cmd;
}

}  // namespace passive_force_control::mpc
