#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "passive_force_control/nodelet_support/trajectory_conversion.h"

namespace passive_force_control::nodelet_support {
namespace {

constexpr double kTolerance = 1e-2;

trajectory_msgs::MultiDOFJointTrajectoryPoint point(double t, double x, double yaw) {
  trajectory_msgs::MultiDOFJointTrajectoryPoint p;
  geometry_msgs::Transform tr;
  tr.translation.x = x;
  tr.translation.z = 1.0;
  tr.rotation.w = std::cos(yaw / 2.0);
  tr.rotation.z = std::sin(yaw / 2.0);
  p.transforms.push_back(tr);
  p.time_from_start = ros::Duration(t);
  return p;
}

trajectory_msgs::MultiDOFJointTrajectory twoPoints(double stamp) {
  trajectory_msgs::MultiDOFJointTrajectory msg;
  msg.header.stamp = ros::Time(stamp);
  msg.points = {point(0.0, 0.0, 0.0), point(2.0, 1.0, 0.5)};
  msg.points[1].velocities.resize(1);
  msg.points[1].velocities[0].linear.x = 0.25;
  return msg;
}

TEST(TrajectoryConversion, StampedPointsGetAbsoluteTimesPositionsYawAndVelocities) {
  std::vector<TrajectorySample> s;
  ASSERT_EQ(trajectoryFromMsg(twoPoints(10.0), 99.0, kTolerance, &s), "");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_DOUBLE_EQ(s[0].time, 10.0);
  EXPECT_DOUBLE_EQ(s[1].time, 12.0);
  EXPECT_DOUBLE_EQ(s[1].position.x(), 1.0);
  EXPECT_DOUBLE_EQ(s[1].position.z(), 1.0);
  EXPECT_NEAR(s[1].yaw, 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(s[1].velocity.x(), 0.25);
  EXPECT_TRUE(s[0].velocity.isZero());  // a point without velocity: zero
  EXPECT_TRUE(s[1].acceleration.isZero());
}

TEST(TrajectoryConversion, AnUnstampedMessageStartsNow) {
  std::vector<TrajectorySample> s;
  ASSERT_EQ(trajectoryFromMsg(twoPoints(0.0), 5.0, kTolerance, &s), "");
  EXPECT_DOUBLE_EQ(s[0].time, 5.0);
  EXPECT_DOUBLE_EQ(s[1].time, 7.0);
}

TEST(TrajectoryConversion, RefusesWhatNoConsumerCanFly) {
  std::vector<TrajectorySample> s;
  trajectory_msgs::MultiDOFJointTrajectory empty;
  EXPECT_EQ(trajectoryFromMsg(empty, 0.0, kTolerance, &s), "no points");

  auto two_joints = twoPoints(1.0);
  two_joints.points[1].transforms.push_back(two_joints.points[1].transforms[0]);
  EXPECT_NE(trajectoryFromMsg(two_joints, 0.0, kTolerance, &s).find("point 1"), std::string::npos);
  EXPECT_TRUE(s.empty());  // nothing half-converted is left behind

  auto no_transform = twoPoints(1.0);
  no_transform.points[0].transforms.clear();
  EXPECT_NE(trajectoryFromMsg(no_transform, 0.0, kTolerance, &s), "");

  auto nan_position = twoPoints(1.0);
  nan_position.points[0].transforms[0].translation.y = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(trajectoryFromMsg(nan_position, 0.0, kTolerance, &s), "");

  auto inf_velocity = twoPoints(1.0);
  inf_velocity.points[1].velocities[0].linear.z = std::numeric_limits<double>::infinity();
  EXPECT_NE(trajectoryFromMsg(inf_velocity, 0.0, kTolerance, &s), "");

  auto two_velocities = twoPoints(1.0);
  two_velocities.points[1].velocities.resize(2);
  EXPECT_NE(trajectoryFromMsg(two_velocities, 0.0, kTolerance, &s), "");

  auto bad_quaternion = twoPoints(1.0);
  bad_quaternion.points[0].transforms[0].rotation.w = 0.5;  // |q| = 0.5
  EXPECT_NE(trajectoryFromMsg(bad_quaternion, 0.0, kTolerance, &s).find("quaternion"),
            std::string::npos);
}

}  // namespace
}  // namespace passive_force_control::nodelet_support
