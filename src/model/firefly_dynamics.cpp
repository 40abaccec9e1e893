#include "passive_force_control/model/firefly_dynamics.h"

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::model {

// The bodies live in internal functions that every public entry point calls: with -fPIC the
// exported members may be interposed, so the compiler would not inline one into another, and
// step() as a chain of member calls costs measurably more than one function.
namespace {

inline RotorTerms rotorTermsOf(const FireflyParameters& p, const RotorAllocation& allocation,
                               const RotorVector& n) {
  RotorTerms r;
  r.wrench = allocation.wrench(n);
  r.drag_gain = -p.drag_coefficient * n.cwiseAbs().sum();           // eq. 4
  r.gyroscopic_gain = p.rotor_inertia * p.rotor_directions.dot(n);  // eq. 7, signed
  return r;
}

inline Eigen::Vector3d rotorDragOf(const RigidBodyState& s, const RotorTerms& r) {
  Eigen::Vector3d v_body = s.orientation.conjugate() * s.velocity;
  v_body.z() = 0.0;
  return r.drag_gain * v_body;  // eq. 4
}

inline Eigen::Vector3d gyroscopicTorqueOf(const Eigen::Vector3d& w, const RotorTerms& r) {
  return r.gyroscopic_gain * Eigen::Vector3d(w.y(), -w.x(), 0.0);  // eq. 7
}

inline Eigen::Vector3d rotorForceWorldOf(const RigidBodyState& s, const RotorTerms& r) {
  const Eigen::Vector3d body_force = Eigen::Vector3d(0.0, 0.0, r.wrench[3]) + rotorDragOf(s, r);
  return s.orientation * body_force;
}

inline RateTorques rateTorquesOf(const Eigen::Vector3d& inertia, const Eigen::Vector3d& w,
                                 const RotorTerms& r) {
  RateTorques t;
  t.inertial = w.cross(inertia.cwiseProduct(w));
  t.gyroscopic = gyroscopicTorqueOf(w, r);
  return t;
}

inline StateDerivative derivativeOf(double mass_inverse, const Eigen::Vector3d& inertia_inverse,
                                    double gravity, const RotorTerms& r,
                                    const Eigen::Vector3d& rotor_force_world,
                                    const RateTorques& rate, const ExternalWrench& ext) {
  const RotorWrench& u = r.wrench;
  StateDerivative d;
  d.linear_acceleration =
      mass_inverse * (rotor_force_world + ext.force) - Eigen::Vector3d(0.0, 0.0, gravity);  // eq. 3
  const Eigen::Vector3d torque =
      Eigen::Vector3d(u[0], u[1], u[2] + ext.yaw_torque) - rate.inertial - rate.gyroscopic;
  d.angular_acceleration = inertia_inverse.cwiseProduct(torque);  // eq. 5
  return d;
}

inline RigidBodyState stepOf(const FireflyParameters& p, double mass_inverse,
                             const Eigen::Vector3d& inertia_inverse, const RigidBodyState& s,
                             const RotorTerms& r, const ExternalWrench& ext, double dt) {
  const StateDerivative d =
      derivativeOf(mass_inverse, inertia_inverse, p.gravity, r, rotorForceWorldOf(s, r),
                   rateTorquesOf(p.inertia, s.angular_velocity, r), ext);
  RigidBodyState next;
  next.position = FireflyDynamics::euler(s.position, s.velocity, dt);
  next.velocity = FireflyDynamics::euler(s.velocity, d.linear_acceleration, dt);
  next.orientation = integrateBodyRate(s.orientation, s.angular_velocity, dt);
  next.angular_velocity = FireflyDynamics::euler(s.angular_velocity, d.angular_acceleration, dt);
  return next;
}

}  // namespace

FireflyDynamics::FireflyDynamics(const FireflyParameters& params)
    : params_(params),
      allocation_(params),
      inertia_inverse_(params.inertia.cwiseInverse()),
      mass_inverse_(1.0 / params.totalMass()) {}

RotorTerms FireflyDynamics::rotorTerms(const RotorVector& n) const {
  return rotorTermsOf(params_, allocation_, n);
}

Eigen::Vector3d FireflyDynamics::rotorDrag(const RigidBodyState& s, const RotorVector& n) const {
  return rotorDragOf(s, rotorTerms(n));
}

Eigen::Vector3d FireflyDynamics::rotorDrag(const RigidBodyState& s, const RotorTerms& r) const {
  return rotorDragOf(s, r);
}

Eigen::Vector3d FireflyDynamics::gyroscopicTorque(const Eigen::Vector3d& w,
                                                  const RotorVector& n) const {
  return gyroscopicTorqueOf(w, rotorTerms(n));
}

Eigen::Vector3d FireflyDynamics::gyroscopicTorque(const Eigen::Vector3d& w,
                                                  const RotorTerms& r) const {
  return gyroscopicTorqueOf(w, r);
}

Eigen::Vector3d FireflyDynamics::rotorForceWorld(const RigidBodyState& s,
                                                 const RotorTerms& r) const {
  return rotorForceWorldOf(s, r);
}

RateTorques FireflyDynamics::rateTorques(const Eigen::Vector3d& w, const RotorTerms& r) const {
  return rateTorquesOf(params_.inertia, w, r);
}

StateDerivative FireflyDynamics::derivative(const RigidBodyState& s, const RotorVector& n,
                                            const ExternalWrench& ext) const {
  return derivative(s, rotorTerms(n), ext);
}

StateDerivative FireflyDynamics::derivative(const RigidBodyState& s, const RotorTerms& r,
                                            const ExternalWrench& ext) const {
  return derivativeOf(mass_inverse_, inertia_inverse_, params_.gravity, r, rotorForceWorldOf(s, r),
                      rateTorquesOf(params_.inertia, s.angular_velocity, r), ext);
}

StateDerivative FireflyDynamics::derivative(const RotorTerms& r,
                                            const Eigen::Vector3d& rotor_force_world,
                                            const RateTorques& rate,
                                            const ExternalWrench& ext) const {
  return derivativeOf(mass_inverse_, inertia_inverse_, params_.gravity, r, rotor_force_world, rate,
                      ext);
}

RigidBodyState FireflyDynamics::step(const RigidBodyState& s, const RotorVector& n,
                                     const ExternalWrench& ext, double dt) const {
  return stepOf(params_, mass_inverse_, inertia_inverse_, s, rotorTermsOf(params_, allocation_, n),
                ext, dt);
}

RigidBodyState FireflyDynamics::step(const RigidBodyState& s, const RotorTerms& r,
                                     const ExternalWrench& ext, double dt) const {
  return stepOf(params_, mass_inverse_, inertia_inverse_, s, r, ext, dt);
}

}  // namespace passive_force_control::model
