#include "synthetic_flight.h"

#include <algorithm>
#include <utility>

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::test {

namespace {
constexpr double kSubstep = 0.001;
constexpr double kHoverHeight = 1.5;

struct Reference {
  Eigen::Vector3d position = Eigen::Vector3d(0.0, 0.0, kHoverHeight);
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();
  double yaw = 0.0;
};

Reference reference(Trajectory trajectory, double t) {
  Reference r;
  if (trajectory == Trajectory::kFigureEight) {
    const double w = 0.5;  // peak speed ~1.4 m/s, mean ~1 m/s
    r.position = Eigen::Vector3d(2.0 * std::sin(w * t), std::sin(2.0 * w * t), kHoverHeight);
    r.velocity = Eigen::Vector3d(2.0 * w * std::cos(w * t), 2.0 * w * std::cos(2.0 * w * t), 0.0);
    r.acceleration =
        Eigen::Vector3d(-2.0 * w * w * std::sin(w * t), -4.0 * w * w * std::sin(2.0 * w * t), 0.0);
    r.yaw = 0.3 * std::sin(0.2 * t);
  }
  return r;
}
}  // namespace

SyntheticFlight::SyntheticFlight(const model::FireflyParameters& params, Trajectory trajectory,
                                 WrenchProfile wrench, unsigned seed, SensorNoise noise)
    : dynamics_(params),
      trajectory_(trajectory),
      wrench_(std::move(wrench)),
      noise_(noise),
      rng_(seed) {
  const Reference r = reference(trajectory, 0.0);
  state_.position = r.position;
  state_.velocity = r.velocity;
  rotor_speeds_ = model::RotorVector::Constant(params.hoverRotorSpeed());
}

model::RotorVector SyntheticFlight::control(double t) const {
  const model::FireflyParameters& p = dynamics_.parameters();
  const double m = p.totalMass();
  const Eigen::Matrix3d rotation = state_.orientation.toRotationMatrix();
  Eigen::Matrix3d desired;
  double thrust = 0.0;
  if (trajectory_ == Trajectory::kAttitudeSweep) {
    // Attitude commanded directly; thrust holds altitude (climb rate damped).
    const double roll = (60.0 * M_PI / 180.0) * std::sin(2.0 * M_PI * t / 4.0);
    const double yaw = model::wrapAngle(1.5 * t);
    desired = model::quaternionFromRollPitchYaw(roll, 0.0, yaw).toRotationMatrix();
    const double az = 2.0 * (kHoverHeight - state_.position.z()) - 2.0 * state_.velocity.z();
    thrust = m * (p.gravity + az) / std::max(0.3, rotation(2, 2));
  } else {
    const Reference r = reference(trajectory_, t);
    const Eigen::Vector3d acc = r.acceleration + 4.0 * (r.position - state_.position) +
                                3.2 * (r.velocity - state_.velocity);
    const Eigen::Vector3d f = m * (acc + Eigen::Vector3d(0.0, 0.0, p.gravity));
    const Eigen::Vector3d z = f.normalized();
    const Eigen::Vector3d x_c(std::cos(r.yaw), std::sin(r.yaw), 0.0);
    const Eigen::Vector3d y = z.cross(x_c).normalized();
    desired.col(0) = y.cross(z);
    desired.col(1) = y;
    desired.col(2) = z;
    thrust = f.dot(rotation.col(2));
  }
  // Geometric attitude law (Lee et al.): e_R = vee(Rd' R - R' Rd) / 2.
  const Eigen::Matrix3d e = desired.transpose() * rotation - rotation.transpose() * desired;
  const Eigen::Vector3d e_r(0.5 * e(2, 1), 0.5 * e(0, 2), 0.5 * e(1, 0));
  const Eigen::Vector3d kr(225.0, 225.0, 36.0), kw(21.0, 21.0, 12.0);  // omega_n 15, 15, 6
  const Eigen::Vector3d& w = state_.angular_velocity;
  const Eigen::Vector3d torque =
      p.inertia.cwiseProduct(-kr.cwiseProduct(e_r) - kw.cwiseProduct(w)) +
      w.cross(p.inertia.cwiseProduct(w));
  model::RotorWrench u;
  u << torque, std::clamp(thrust, 0.0, p.maxThrust());
  return dynamics_.allocation().rotorSpeeds(u);
}

FlightFrame SyntheticFlight::next() {
  FlightFrame f;
  f.time = time_;
  f.truth = state_;
  f.truth_wrench = wrench_(time_);

  f.odometry.time = time_;
  for (int i = 0; i < 3; ++i) {
    f.odometry.position[i] = state_.position[i] + noise_.position * gauss_(rng_);
    f.odometry.velocity[i] = state_.velocity[i] + noise_.velocity * gauss_(rng_);
    f.odometry.angular_velocity[i] =
        state_.angular_velocity[i] + noise_.angular_velocity * gauss_(rng_);
  }
  Eigen::Vector3d attitude_noise;
  for (int i = 0; i < 3; ++i) attitude_noise[i] = noise_.attitude * gauss_(rng_);
  f.odometry.orientation = state_.orientation * model::quaternionFromRotationVector(attitude_noise);
  f.body_velocity = f.odometry.orientation.conjugate() * f.odometry.velocity;
  for (int i = 0; i < model::kRotorCount; ++i) {
    f.rotor_speeds[i] = rotor_speeds_[i] * (1.0 + noise_.rotor_speed_fraction * gauss_(rng_));
  }

  const model::RotorVector command = control(time_);
  const double lag = kSubstep / dynamics_.parameters().motor_time_constant;
  for (int k = 0; k < 10; ++k) {
    const double t = time_ + k * kSubstep;
    rotor_speeds_ += lag * (command - rotor_speeds_);
    state_ = dynamics_.step(state_, rotor_speeds_, wrench_(t), kSubstep);
  }
  time_ += kSamplePeriod;
  // Round to the 10 ms grid so that stamps do not drift.
  time_ = std::round(time_ / kSamplePeriod) * kSamplePeriod;
  return f;
}

WrenchProfile stepProfile(std::vector<WrenchStep> steps) {
  return [steps = std::move(steps)](double t) {
    model::ExternalWrench w;
    for (const WrenchStep& s : steps) {
      if (t >= s.start && t < s.end) {
        w.force += s.wrench.force;
        w.yaw_torque += s.wrench.yaw_torque;
      }
    }
    return w;
  };
}

}  // namespace passive_force_control::test
