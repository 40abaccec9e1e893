#pragma once

// One conversion and validation of a trajectory_msgs/MultiDOFJointTrajectory (one joint: the
// vehicle) for every consumer (the admittance's desired_trajectory, the MPC's
// reference_trajectory).
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <Eigen/Core>
#include <string>
#include <vector>

namespace passive_force_control::nodelet_support {

struct TrajectorySample {
  double time = 0.0;  // s, absolute: the header stamp (or `now` if unstamped) + time_from_start
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0.0;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();      // zero when the point has none
  Eigen::Vector3d acceleration = Eigen::Vector3d::Zero();  // zero when the point has none
};

/// Fills `samples` (cleared first) and returns "" or the reason the message is refused: no
/// points, a point without exactly one transform or with more than one velocity/acceleration, a
/// value that is not finite, a quaternion that is not unit within `quaternion_tolerance`. The
/// frame is the caller's to check; times are the consumer's (each core checks their order).
std::string trajectoryFromMsg(const trajectory_msgs::MultiDOFJointTrajectory& msg, double now,
                              double quaternion_tolerance, std::vector<TrajectorySample>* samples);

}  // namespace passive_force_control::nodelet_support
