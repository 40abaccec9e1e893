#pragma once

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/rigid_body_state.h"
#include "passive_force_control/model/rotor_allocation.h"

namespace passive_force_control::model {

struct StateDerivative {
  Eigen::Vector3d linear_acceleration;   // world frame, eq. 3
  Eigen::Vector3d angular_acceleration;  // body frame, eq. 5
};

/// The terms of eq. 1, 4 and 7 that read only the rotor speeds: the same for every state
/// stepped with one rotor-speed sample (the UKF's sigma points compute them once).
struct RotorTerms {
  RotorWrench wrench = RotorWrench::Zero();  // U = K A n^2, eq. 1
  double drag_gain = 0.0;                    // -k_drag sum|n_i|, eq. 4
  double gyroscopic_gain = 0.0;              // J_r sum(dir_i n_i), eq. 7
};

/// The torques of eq. 5 that read only the body rate omega.
struct RateTorques {
  Eigen::Vector3d inertial = Eigen::Vector3d::Zero();    // omega x (J omega)
  Eigen::Vector3d gyroscopic = Eigen::Vector3d::Zero();  // eq. 7
};

/// Continuous dynamics of eq. 3-7 and the discrete step of eq. 8.
///
/// Besides derivative() and step(), the pieces they are made of are public so that a caller
/// stepping many states that share some components (the UKF's sigma points) can evaluate the
/// shared pieces once: rotorTerms() reads only n, rotorForceWorld() only q and v (and n),
/// rateTorques() only omega (and n). derivative() and step() are composed of exactly these
/// pieces, so a shared piece gives the same bits as recomputing it.
class FireflyDynamics {
 public:
  explicit FireflyDynamics(const FireflyParameters& params);

  const FireflyParameters& parameters() const { return params_; }
  const RotorAllocation& allocation() const { return allocation_; }

  RotorTerms rotorTerms(const RotorVector& rotor_speeds) const;

  /// Rotor drag of eq. 4 in the body frame: -k_drag sum|n_i| [v_Bx, v_By, 0], opposing the
  /// body-frame horizontal velocity.
  Eigen::Vector3d rotorDrag(const RigidBodyState& state, const RotorVector& rotor_speeds) const;
  Eigen::Vector3d rotorDrag(const RigidBodyState& state, const RotorTerms& rotor) const;

  /// Gyroscopic rotor torque of eq. 7, written from the rotors' angular momentum
  /// h = J_r sum(dir_i n_i) z_B: tau = omega x h = J_r Omega_r [w_y, -w_x, 0]. The paper prints
  /// [w_y, w_x] and an unsigned sum; this is the physical form (tested against MuJoCo).
  Eigen::Vector3d gyroscopicTorque(const Eigen::Vector3d& angular_velocity,
                                   const RotorVector& rotor_speeds) const;
  Eigen::Vector3d gyroscopicTorque(const Eigen::Vector3d& angular_velocity,
                                   const RotorTerms& rotor) const;

  /// Eq. 3's rotor force in the world frame, R(q) (U_4 z_B + rotor drag).
  Eigen::Vector3d rotorForceWorld(const RigidBodyState& state, const RotorTerms& rotor) const;
  RateTorques rateTorques(const Eigen::Vector3d& angular_velocity, const RotorTerms& rotor) const;

  StateDerivative derivative(const RigidBodyState& state, const RotorVector& rotor_speeds,
                             const ExternalWrench& external) const;
  StateDerivative derivative(const RigidBodyState& state, const RotorTerms& rotor,
                             const ExternalWrench& external) const;
  /// Eq. 3 and 5 from their pieces.
  StateDerivative derivative(const RotorTerms& rotor, const Eigen::Vector3d& rotor_force_world,
                             const RateTorques& rate_torques, const ExternalWrench& external) const;

  /// Eq. 8: forward Euler for p, v, omega; q on the manifold, q <- q * exp(omega dt / 2).
  RigidBodyState step(const RigidBodyState& state, const RotorVector& rotor_speeds,
                      const ExternalWrench& external, double dt) const;
  RigidBodyState step(const RigidBodyState& state, const RotorTerms& rotor,
                      const ExternalWrench& external, double dt) const;

  /// Eq. 8's forward Euler of one vector component, x + dt x_dot.
  static Eigen::Vector3d euler(const Eigen::Vector3d& x, const Eigen::Vector3d& x_dot, double dt) {
    return x + dt * x_dot;
  }

 private:
  FireflyParameters params_;
  RotorAllocation allocation_;
  Eigen::Vector3d inertia_inverse_;
  double mass_inverse_;
};

}  // namespace passive_force_control::model
