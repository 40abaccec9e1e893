#pragma once

// Test-only helpers for the world tests: paths, config loading and a simple position
// controller that flies a vehicle through the autopilot interface. Not product code.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <string>

#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/sim/mujoco_world.h"

namespace passive_force_control::sim::testing {

inline std::string sourcePath(const std::string& relative) {
  return std::string(PFC_SOURCE_DIR) + "/" + relative;
}

inline WorldConfig sceneConfig(const std::string& scene_yaml) {
  return WorldConfig::fromYamlFile(sourcePath("config/scenes/" + scene_yaml));
}

/// A config for a test MJCF under test/sim/models with one vehicle `firefly1`.
inline WorldConfig testSceneConfig(const std::string& mjcf) {
  WorldConfig c;
  c.scene_file = sourcePath("test/sim/models/" + mjcf);
  c.firefly_parameters_file = sourcePath("config/firefly.yaml");
  VehicleConfig v;
  v.name = "firefly1";
  c.vehicles.push_back(v);
  return c;
}

/// PD position + velocity feed-forward -> attitude/thrust, the textbook near-hover inversion
/// (thrust along z_B, roll/pitch from the desired horizontal acceleration in the yaw frame).
class SimplePositionController {
 public:
  explicit SimplePositionController(double mass, double gravity = 9.81)
      : mass_(mass), gravity_(gravity) {}

  AttitudeThrustCommand command(const StateEstimate& est, const Eigen::Vector3d& position_ref,
                                const Eigen::Vector3d& velocity_ref, bool hold_position = true) {
    Eigen::Vector3d a = kv_ * (velocity_ref - est.velocity);
    if (hold_position) a += kp_ * (position_ref - est.position);
    a.x() = std::clamp(a.x(), -4.0, 4.0);
    a.y() = std::clamp(a.y(), -4.0, 4.0);
    a.z() = std::clamp(a.z(), -4.0, 4.0);
    const double yaw = model::yawFromQuaternion(est.orientation);
    const double ax = std::cos(yaw) * a.x() + std::sin(yaw) * a.y();  // yaw frame
    const double ay = -std::sin(yaw) * a.x() + std::cos(yaw) * a.y();
    AttitudeThrustCommand c;
    c.pitch = std::atan2(ax, gravity_ + a.z());
    c.roll = std::atan2(-ay, gravity_ + a.z());
    c.yaw_rate = -1.0 * yaw;
    c.thrust = mass_ * (gravity_ + a.z()) / (std::cos(c.roll) * std::cos(c.pitch));
    return c;
  }

 private:
  double mass_;
  double gravity_;
  double kp_ = 4.0;
  double kv_ = 3.0;
};

}  // namespace passive_force_control::sim::testing
