#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace passive_force_control::model {

/// Vehicle state s = [p, v, q, omega] of eq. 9. p, v in the world frame (ENU), q rotates
/// body (FLU) to world, Hamilton, Eigen (w, x, y, z); omega in the body frame.
struct RigidBodyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
};

/// External disturbance of the paper: force in the world frame, torque about z_B.
struct ExternalWrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();
  double yaw_torque = 0.0;
};

}  // namespace passive_force_control::model
