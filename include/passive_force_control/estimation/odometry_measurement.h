#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace passive_force_control::estimation {

/// One odometry sample as the filter consumes it (measurement z of eq. 15). Velocity in the
/// world frame, angular velocity in the body frame, orientation body -> world (may arrive
/// slightly off unit; the input checker normalizes or rejects it).
struct OdometryMeasurement {
  double time = 0.0;  // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();
};

/// nav_msgs/Odometry carries the twist in the child (body) frame: v_world = R(q) v_body.
/// The only conversion between the ROS message and the filter, shared by the nodelet and the
/// tests so that both feed the core identical numbers. The quaternion is normalized for the
/// rotation only; the measurement keeps the raw one for the checker.
OdometryMeasurement measurementFromBodyTwist(double time, const Eigen::Vector3d& position,
                                             const Eigen::Quaterniond& orientation,
                                             const Eigen::Vector3d& body_velocity,
                                             const Eigen::Vector3d& body_angular_velocity);

/// For drivers whose odometry twist is in the world frame (child_frame_id equal to the header
/// frame): omega_body = R(q)' omega_world.
OdometryMeasurement measurementFromWorldTwist(double time, const Eigen::Vector3d& position,
                                              const Eigen::Quaterniond& orientation,
                                              const Eigen::Vector3d& world_velocity,
                                              const Eigen::Vector3d& world_angular_velocity);

}  // namespace passive_force_control::estimation
