#pragma once

#include <Eigen/Core>
#include <array>

#include "passive_force_control/model/firefly_parameters.h"

namespace passive_force_control::sim {

class CheckpointWriter;
class CheckpointReader;

/// A force and a torque about the centre of mass, both in the body frame.
struct BodyWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
};

/// What the six spinning rotors do to the airframe, rotor by rotor (the world's own
/// implementation, independent of model::FireflyDynamics, which the cross-check test compares
/// it with): thrust k_n n^2 along z_B at each rotor position, the drag moment -dir k_m T about
/// z_B, the gyroscopic torque -omega x h of the rotors' angular momentum, and rotor drag
/// opposing the horizontal body velocity (eq. 4).
class RotorForces {
 public:
  explicit RotorForces(const model::FireflyParameters& params);

  BodyWrench wrench(const Eigen::Vector3d& velocity_body, const Eigen::Vector3d& angular_velocity,
                    const model::RotorVector& rotor_speeds) const;
  /// Rotor drag (body frame) at a velocity of the body relative to the air (body frame):
  /// -k_drag sum|n_i| [v_x, v_y, 0] (RotorS gazebo_motor_model; docs/sim.md). wrench() applies
  /// it at the body's velocity over ground (still air); the wind fault adds the difference.
  Eigen::Vector3d rotorDrag(const Eigen::Vector3d& air_velocity_body,
                            const model::RotorVector& rotor_speeds) const;

  const Eigen::Vector3d& rotorPosition(int i) const { return positions_[i]; }
  /// Battery sag: the thrust (and with it the drag moment) per n^2 is scaled by `scale`.
  void setThrustScale(double scale) { thrust_scale_ = scale; }
  double thrustScale() const { return thrust_scale_; }
  /// Per-rotor thrust factor (rotor_efficiency fault), 1 = healthy; the drag moment follows.
  void setRotorEfficiency(const model::RotorVector& efficiency) { efficiency_ = efficiency; }

  /// The thrust scale and the rotor efficiencies (the parameters come from the constructor).
  void save(CheckpointWriter& w) const;
  void restore(CheckpointReader& r);

 private:
  model::FireflyParameters params_;
  double thrust_scale_ = 1.0;
  model::RotorVector efficiency_ = model::RotorVector::Ones();
  std::array<Eigen::Vector3d, model::kRotorCount> positions_;
};

/// First-order motors with speed limits: n' = (n_set - n) / tau, integrated exactly per step.
class FirstOrderMotors {
 public:
  FirstOrderMotors(double time_constant, double max_speed, double dt);
  void reset(const model::RotorVector& speeds) { speeds_ = speeds; }
  const model::RotorVector& step(const model::RotorVector& setpoints);
  const model::RotorVector& speeds() const { return speeds_; }

  /// The rotor speeds; restore() refuses non-finite or negative ones.
  void save(CheckpointWriter& w) const;
  void restore(CheckpointReader& r);

 private:
  double alpha_;
  double max_speed_;
  model::RotorVector speeds_ = model::RotorVector::Zero();
};

}  // namespace passive_force_control::sim
