#include "passive_force_control/nodelet_support/trajectory_conversion.h"

#include <tf2_eigen/tf2_eigen.h>

#include "passive_force_control/nodelet_support/odometry_conversion.h"

namespace passive_force_control::nodelet_support {

std::string trajectoryFromMsg(const trajectory_msgs::MultiDOFJointTrajectory& msg, double now,
                              double quaternion_tolerance, std::vector<TrajectorySample>* samples) {
  samples->clear();
  if (msg.points.empty()) return "no points";
  const double start = msg.header.stamp.isZero() ? now : msg.header.stamp.toSec();
  samples->reserve(msg.points.size());
  for (std::size_t i = 0; i < msg.points.size(); ++i) {
    const auto& p = msg.points[i];
    const std::string point = "point " + std::to_string(i);
    if (p.transforms.size() != 1 || p.velocities.size() > 1 || p.accelerations.size() > 1) {
      samples->clear();
      return point + ": needs exactly one transform and at most one velocity/acceleration";
    }
    TrajectorySample s;
    s.time = start + p.time_from_start.toSec();
    const bool pose_ok = positionYawFromMsg(p.transforms[0].translation, p.transforms[0].rotation,
                                            quaternion_tolerance, &s.position, &s.yaw);
    if (!p.velocities.empty()) tf2::fromMsg(p.velocities[0].linear, s.velocity);
    if (!p.accelerations.empty()) tf2::fromMsg(p.accelerations[0].linear, s.acceleration);
    if (!pose_ok || !s.velocity.allFinite() || !s.acceleration.allFinite() ||
        !std::isfinite(s.time)) {
      samples->clear();
      return point + ": not finite or its quaternion is not unit";
    }
    samples->push_back(s);
  }
  return "";
}

}  // namespace passive_force_control::nodelet_support
