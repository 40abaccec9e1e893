#pragma once

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/rigid_body_state.h"
#include "passive_force_control/model/rotor_allocation.h"

namespace passive_force_control::model {

struct StateDerivative {
  Eigen::Vector3d linear_acceleration;   // world frame, eq. 3
  Eigen::Vector3d angular_acceleration;  // body frame, eq. 5
};

/// Continuous dynamics of eq. 3-7 and the discrete step of eq. 8.
class FireflyDynamics {
 public:
  explicit FireflyDynamics(const FireflyParameters& params);

  const FireflyParameters& parameters() const { return params_; }
  const RotorAllocation& allocation() const { return allocation_; }

  /// Rotor drag of eq. 4 in the body frame: -k_drag sum|n_i| [v_Bx, v_By, 0], opposing the
  /// body-frame horizontal velocity.
  Eigen::Vector3d rotorDrag(const RigidBodyState& state, const RotorVector& rotor_speeds) const;

  /// Gyroscopic rotor torque of eq. 7, written from the rotors' angular momentum
  /// h = J_r sum(dir_i n_i) z_B: tau = omega x h = J_r Omega_r [w_y, -w_x, 0]. The paper prints
  /// [w_y, w_x] and an unsigned sum; this is the physical form (tested against MuJoCo).
  Eigen::Vector3d gyroscopicTorque(const Eigen::Vector3d& angular_velocity,
                                   const RotorVector& rotor_speeds) const;

  StateDerivative derivative(const RigidBodyState& state, const RotorVector& rotor_speeds,
                             const ExternalWrench& external) const;

  /// Eq. 8: forward Euler for p, v, omega; q on the manifold, q <- q * exp(omega dt / 2).
  RigidBodyState step(const RigidBodyState& state, const RotorVector& rotor_speeds,
                      const ExternalWrench& external, double dt) const;

 private:
  FireflyParameters params_;
  RotorAllocation allocation_;
  Eigen::Vector3d inertia_inverse_;
  double mass_inverse_;
};

}  // namespace passive_force_control::model
