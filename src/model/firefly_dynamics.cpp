#include "passive_force_control/model/firefly_dynamics.h"

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::model {

FireflyDynamics::FireflyDynamics(const FireflyParameters& params)
    : params_(params),
      allocation_(params),
      inertia_inverse_(params.inertia.cwiseInverse()),
      mass_inverse_(1.0 / params.totalMass()) {}

RotorTerms FireflyDynamics::rotorTerms(const RotorVector& n) const {
  RotorTerms r;
  r.wrench = allocation_.wrench(n);
  r.drag_gain = -params_.drag_coefficient * n.cwiseAbs().sum();                 // eq. 4
  r.gyroscopic_gain = params_.rotor_inertia * params_.rotor_directions.dot(n);  // eq. 7, signed
  return r;
}

Eigen::Vector3d FireflyDynamics::rotorDrag(const RigidBodyState& s, const RotorVector& n) const {
  return rotorDrag(s, rotorTerms(n));
}

Eigen::Vector3d FireflyDynamics::rotorDrag(const RigidBodyState& s, const RotorTerms& r) const {
  Eigen::Vector3d v_body = s.orientation.conjugate() * s.velocity;
  v_body.z() = 0.0;
  return r.drag_gain * v_body;  // eq. 4
}

Eigen::Vector3d FireflyDynamics::gyroscopicTorque(const Eigen::Vector3d& w,
                                                  const RotorVector& n) const {
  return gyroscopicTorque(w, rotorTerms(n));
}

Eigen::Vector3d FireflyDynamics::gyroscopicTorque(const Eigen::Vector3d& w,
                                                  const RotorTerms& r) const {
  return r.gyroscopic_gain * Eigen::Vector3d(w.y(), -w.x(), 0.0);  // eq. 7
}

Eigen::Vector3d FireflyDynamics::rotorForceWorld(const RigidBodyState& s,
                                                 const RotorTerms& r) const {
  const Eigen::Vector3d body_force = Eigen::Vector3d(0.0, 0.0, r.wrench[3]) + rotorDrag(s, r);
  return s.orientation * body_force;
}

RateTorques FireflyDynamics::rateTorques(const Eigen::Vector3d& w, const RotorTerms& r) const {
  RateTorques t;
  t.inertial = w.cross(params_.inertia.cwiseProduct(w));
  t.gyroscopic = gyroscopicTorque(w, r);
  return t;
}

StateDerivative FireflyDynamics::derivative(const RigidBodyState& s, const RotorVector& n,
                                            const ExternalWrench& ext) const {
  return derivative(s, rotorTerms(n), ext);
}

StateDerivative FireflyDynamics::derivative(const RigidBodyState& s, const RotorTerms& r,
                                            const ExternalWrench& ext) const {
  return derivative(r, rotorForceWorld(s, r), rateTorques(s.angular_velocity, r), ext);
}

StateDerivative FireflyDynamics::derivative(const RotorTerms& r,
                                            const Eigen::Vector3d& rotor_force_world,
                                            const RateTorques& rate,
                                            const ExternalWrench& ext) const {
  const RotorWrench& u = r.wrench;
  StateDerivative d;
  d.linear_acceleration = mass_inverse_ * (rotor_force_world + ext.force) -
                          Eigen::Vector3d(0.0, 0.0, params_.gravity);  // eq. 3
  const Eigen::Vector3d torque =
      Eigen::Vector3d(u[0], u[1], u[2] + ext.yaw_torque) - rate.inertial - rate.gyroscopic;
  d.angular_acceleration = inertia_inverse_.cwiseProduct(torque);  // eq. 5
  return d;
}

RigidBodyState FireflyDynamics::step(const RigidBodyState& s, const RotorVector& n,
                                     const ExternalWrench& ext, double dt) const {
  return step(s, rotorTerms(n), ext, dt);
}

RigidBodyState FireflyDynamics::step(const RigidBodyState& s, const RotorTerms& r,
                                     const ExternalWrench& ext, double dt) const {
  const StateDerivative d = derivative(s, r, ext);
  RigidBodyState next;
  next.position = euler(s.position, s.velocity, dt);
  next.velocity = euler(s.velocity, d.linear_acceleration, dt);
  next.orientation = integrateBodyRate(s.orientation, s.angular_velocity, dt);
  next.angular_velocity = euler(s.angular_velocity, d.angular_acceleration, dt);
  return next;
}

}  // namespace passive_force_control::model
