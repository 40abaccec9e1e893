#include "passive_force_control/sim/rotor_forces.h"

#include "passive_force_control/sim/checkpoint_io.h"

#include <Eigen/Geometry>
#include <cmath>

namespace passive_force_control::sim {

RotorForces::RotorForces(const model::FireflyParameters& params) : params_(params) {
  for (int i = 0; i < model::kRotorCount; ++i) {
    positions_[i] = params.arm_length * Eigen::Vector3d(std::cos(params.rotor_angles[i]),
                                                        std::sin(params.rotor_angles[i]), 0.0);
  }
}

BodyWrench RotorForces::wrench(const Eigen::Vector3d& v_body, const Eigen::Vector3d& omega,
                               const model::RotorVector& n) const {
  BodyWrench w;
  const Eigen::Vector3d z(0.0, 0.0, 1.0);
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  for (int i = 0; i < model::kRotorCount; ++i) {
    const double thrust = thrust_scale_ * efficiency_[i] * params_.thrust_constant * n[i] * n[i];
    const Eigen::Vector3d f = thrust * z;
    w.force += f;
    w.torque += positions_[i].cross(f);
    // A rotor spinning +z (counter-clockwise) is driven against air drag: reaction -z.
    w.torque -= params_.rotor_directions[i] * params_.moment_constant * thrust * z;
    momentum += params_.rotor_inertia * params_.rotor_directions[i] * n[i] * z;
  }
  // Euler's equation of body + spinning rotors: J w' = tau - w x (J w) - w x h.
  w.torque -= omega.cross(momentum);
  w.force += rotorDrag(v_body, n);
  return w;
}

Eigen::Vector3d RotorForces::rotorDrag(const Eigen::Vector3d& v_air,
                                       const model::RotorVector& n) const {
  double speed_sum = 0.0;
  for (int i = 0; i < model::kRotorCount; ++i) speed_sum += std::abs(n[i]);
  return -params_.drag_coefficient * speed_sum * Eigen::Vector3d(v_air.x(), v_air.y(), 0.0);
}

FirstOrderMotors::FirstOrderMotors(double time_constant, double max_speed, double dt)
    : alpha_(1.0 - std::exp(-dt / time_constant)), max_speed_(max_speed) {}

const model::RotorVector& FirstOrderMotors::step(const model::RotorVector& setpoints) {
  const model::RotorVector target = setpoints.cwiseMax(0.0).cwiseMin(max_speed_);
  speeds_ += alpha_ * (target - speeds_);
  speeds_ = speeds_.cwiseMax(0.0).cwiseMin(max_speed_);
  return speeds_;
}

void RotorForces::save(CheckpointWriter& w) const {
  w.section("rotor_forces");
  w.pod(thrust_scale_);
  w.matrix(efficiency_);
}

void RotorForces::restore(CheckpointReader& r) {
  r.section("rotor_forces");
  const double scale = r.finite();
  model::RotorVector efficiency;
  r.matrix(efficiency);
  if (!efficiency.allFinite()) r.fail("non-finite rotor efficiency");
  thrust_scale_ = scale;
  efficiency_ = efficiency;
}

void FirstOrderMotors::save(CheckpointWriter& w) const {
  w.section("motors");
  w.matrix(speeds_);
}

void FirstOrderMotors::restore(CheckpointReader& r) {
  r.section("motors");
  model::RotorVector speeds;
  r.matrix(speeds);
  if (!speeds.allFinite() || (speeds.array() < 0.0).any()) r.fail("bad rotor speed");
  speeds_ = speeds;
}

}  // namespace passive_force_control::sim
