#include "passive_force_control/model/firefly_dynamics.h"

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::model {

FireflyDynamics::FireflyDynamics(const FireflyParameters& params)
    : params_(params),
      allocation_(params),
      inertia_inverse_(params.inertia.cwiseInverse()),
      mass_inverse_(1.0 / params.totalMass()) {}

Eigen::Vector3d FireflyDynamics::rotorDrag(const RigidBodyState& s, const RotorVector& n) const {
  Eigen::Vector3d v_body = s.orientation.conjugate() * s.velocity;
  v_body.z() = 0.0;
  return -params_.drag_coefficient * n.cwiseAbs().sum() * v_body;  // eq. 4
}

Eigen::Vector3d FireflyDynamics::gyroscopicTorque(const Eigen::Vector3d& w,
                                                  const RotorVector& n) const {
  const double omega_r = params_.rotor_directions.dot(n);  // eq. 7, signed sum
  return params_.rotor_inertia * omega_r * Eigen::Vector3d(w.y(), -w.x(), 0.0);
}

StateDerivative FireflyDynamics::derivative(const RigidBodyState& s, const RotorVector& n,
                                            const ExternalWrench& ext) const {
  const RotorWrench u = allocation_.wrench(n);
  StateDerivative d;
  const Eigen::Vector3d body_force = Eigen::Vector3d(0.0, 0.0, u[3]) + rotorDrag(s, n);
  d.linear_acceleration = mass_inverse_ * (s.orientation * body_force + ext.force) -
                          Eigen::Vector3d(0.0, 0.0, params_.gravity);  // eq. 3
  const Eigen::Vector3d& w = s.angular_velocity;
  const Eigen::Vector3d torque = Eigen::Vector3d(u[0], u[1], u[2] + ext.yaw_torque) -
                                 w.cross(params_.inertia.cwiseProduct(w)) - gyroscopicTorque(w, n);
  d.angular_acceleration = inertia_inverse_.cwiseProduct(torque);  // eq. 5
  return d;
}

RigidBodyState FireflyDynamics::step(const RigidBodyState& s, const RotorVector& n,
                                     const ExternalWrench& ext, double dt) const {
  const StateDerivative d = derivative(s, n, ext);
  RigidBodyState next;
  next.position = s.position + dt * s.velocity;
  next.velocity = s.velocity + dt * d.linear_acceleration;
  next.orientation = integrateBodyRate(s.orientation, s.angular_velocity, dt);
  next.angular_velocity = s.angular_velocity + dt * d.angular_acceleration;
  return next;
}

}  // namespace passive_force_control::model
