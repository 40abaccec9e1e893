#pragma once

// TEST ONLY, does not ship: a PD hover controller that stands in for the MPC so that the
// world + bridge rostest can fly a vehicle. Position PD -> desired acceleration -> roll, pitch
// and collective thrust (small-angle inversion), yaw held by a P law on the yaw rate.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace passive_force_control::bridge::test {

struct HoverCommand {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw_rate = 0.0;
  double thrust = 0.0;
};

class HoverTestController {
 public:
  HoverTestController(double mass, double gravity) : mass_(mass), gravity_(gravity) {}

  void setTarget(const Eigen::Vector3d& p) { target_ = p; }

  /// position, velocity in the world frame; orientation body -> world.
  HoverCommand compute(const Eigen::Vector3d& position, const Eigen::Vector3d& velocity,
                       const Eigen::Quaterniond& orientation) const {
    const Eigen::Vector3d e = target_ - position;
    Eigen::Vector3d a(kp_xy_ * e.x() - kd_xy_ * velocity.x(),
                      kp_xy_ * e.y() - kd_xy_ * velocity.y(), kp_z_ * e.z() - kd_z_ * velocity.z());
    a.x() = std::clamp(a.x(), -3.0, 3.0);
    a.y() = std::clamp(a.y(), -3.0, 3.0);
    const Eigen::Matrix3d R = orientation.toRotationMatrix();
    const double yaw = std::atan2(R(1, 0), R(0, 0));
    const double c = std::cos(yaw), s = std::sin(yaw);
    HoverCommand cmd;
    cmd.pitch = (c * a.x() + s * a.y()) / gravity_;
    cmd.roll = (s * a.x() - c * a.y()) / gravity_;
    const double tilt = std::cos(cmd.roll) * std::cos(cmd.pitch);
    cmd.thrust = mass_ * (gravity_ + a.z()) / std::max(0.5, tilt);
    cmd.yaw_rate = -1.0 * yaw;
    return cmd;
  }

  double hoverThrust() const { return mass_ * gravity_; }

 private:
  double mass_;
  double gravity_;
  Eigen::Vector3d target_ = Eigen::Vector3d::Zero();
  double kp_xy_ = 2.0, kd_xy_ = 2.5, kp_z_ = 4.0, kd_z_ = 3.0;
};

}  // namespace passive_force_control::bridge::test
