#include "passive_force_control/estimation/odometry_measurement.h"

namespace passive_force_control::estimation {

OdometryMeasurement measurementFromBodyTwist(double time, const Eigen::Vector3d& position,
                                             const Eigen::Quaterniond& orientation,
                                             const Eigen::Vector3d& body_velocity,
                                             const Eigen::Vector3d& body_angular_velocity) {
  OdometryMeasurement m;
  m.time = time;
  m.position = position;
  m.orientation = orientation;
  // A non-finite quaternion yields a non-finite velocity and a zero one keeps norm 0: the
  // checker rejects both.
  m.velocity = orientation.normalized() * body_velocity;
  m.angular_velocity = body_angular_velocity;
  return m;
}

OdometryMeasurement measurementFromWorldTwist(double time, const Eigen::Vector3d& position,
                                              const Eigen::Quaterniond& orientation,
                                              const Eigen::Vector3d& world_velocity,
                                              const Eigen::Vector3d& world_angular_velocity) {
  OdometryMeasurement m;
  m.time = time;
  m.position = position;
  m.orientation = orientation;
  m.velocity = world_velocity;
  m.angular_velocity = orientation.normalized().conjugate() * world_angular_velocity;
  return m;
}

}  // namespace passive_force_control::estimation
