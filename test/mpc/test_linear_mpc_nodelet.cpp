// Drives the LinearMpc nodelet (real nodelet manager, test/mpc/linear_mpc_nodelet.test) with
// good and bad input and checks what would reach the motors.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <cmath>
#include <deque>
#include <mutex>
#include <string>

#include "passive_force_control/AdmittanceCoupling.h"
#include "passive_force_control/AttitudeThrust.h"

namespace {

constexpr double kHoverThrust = 1.53 * 9.81;

class LinearMpcNodeletTest : public ::testing::Test {
 protected:
  // The spinner's threads run callbacks that lock mutex_: stop them (join) and end the
  // subscriptions before the members are destroyed (mutex_ is destroyed before spinner_).
  void TearDown() override {
    spinner_.stop();
    for (ros::Subscriber* sub : {&cmd_sub_, &path_sub_, &diag_sub_}) sub->shutdown();
  }

  void SetUp() override {
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odometry", 10);
    ref_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("reference", 10);
    traj_pub_ = nh_.advertise<trajectory_msgs::MultiDOFJointTrajectory>("reference_trajectory", 10);
    coupling_pub_ = nh_.advertise<passive_force_control::AdmittanceCoupling>("coupling", 10);
    cmd_sub_ =
        nh_.subscribe("command/attitude_thrust", 100, &LinearMpcNodeletTest::onCommand, this);
    path_sub_ = nh_.subscribe("predicted_trajectory", 10, &LinearMpcNodeletTest::onPath, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 10, &LinearMpcNodeletTest::onDiagnostics, this);
    spinner_.start();
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(15.0);
    while ((odom_pub_.getNumSubscribers() == 0 || ref_pub_.getNumSubscribers() == 0 ||
            coupling_pub_.getNumSubscribers() == 0 || cmd_sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(odom_pub_.getNumSubscribers(), 0u);
    ASSERT_GT(coupling_pub_.getNumSubscribers(), 0u) << "the default MPC subscribes coupling";
  }

  void onCommand(const passive_force_control::AttitudeThrustConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.push_back(*msg);
  }
  void onPath(const nav_msgs::PathConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    last_path_ = *msg;
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArrayConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : msg->status) {
      if (s.name.find("linear mpc") != std::string::npos) last_diag_ = s;
    }
  }

  nav_msgs::Odometry odometry(const ros::Time& stamp, double x = 0.0) {
    nav_msgs::Odometry o;
    o.header.stamp = stamp;
    o.header.frame_id = "world";
    o.child_frame_id = "firefly_test/base_link";
    o.pose.pose.position.x = x;
    o.pose.pose.position.z = 1.6;
    o.pose.pose.orientation.w = 1.0;
    return o;
  }

  // Publishes one odometry message and returns the command answering it.
  passive_force_control::AttitudeThrust exchange(const nav_msgs::Odometry& o) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      commands_.clear();
    }
    odom_pub_.publish(o);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(3.0);
    while (ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& c : commands_) {
          if (c.header.stamp == o.header.stamp) return c;
        }
      }
      ros::WallDuration(0.002).sleep();
    }
    ADD_FAILURE() << "no command for odometry stamped " << o.header.stamp;
    return {};
  }

  void sendReference(double x, double y, double z, const std::string& frame = "world") {
    geometry_msgs::PoseStamped p;
    p.header.stamp = ros::Time::now();
    p.header.frame_id = frame;
    p.pose.position.x = x;
    p.pose.position.y = y;
    p.pose.position.z = z;
    p.pose.orientation.w = 1.0;
    ref_pub_.publish(p);
    ros::WallDuration(0.2).sleep();  // let it arrive before the next odometry
  }

  double diagnosticValue(const std::string& key) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(3.0);
    ros::WallDuration(1.1).sleep();  // diagnostics come at 1 Hz
    while (ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& kv : last_diag_.values) {
          if (kv.key == key) return std::stod(kv.value);
        }
      }
      ros::WallDuration(0.05).sleep();
    }
    ADD_FAILURE() << "no diagnostics value " << key;
    return -1.0;
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{2};
  ros::Publisher odom_pub_, ref_pub_, traj_pub_, coupling_pub_;
  ros::Subscriber cmd_sub_, path_sub_, diag_sub_;
  std::mutex mutex_;
  std::deque<passive_force_control::AttitudeThrust> commands_;
  nav_msgs::Path last_path_;
  diagnostic_msgs::DiagnosticStatus last_diag_;
};

TEST_F(LinearMpcNodeletTest, AllCasesInOneFlight) {
  // 1. Good odometry, no reference yet: it holds where it is (level, hover thrust), one command
  //    per odometry message with the odometry's stamp.
  passive_force_control::AttitudeThrust c = exchange(odometry(ros::Time::now()));
  EXPECT_NEAR(c.roll, 0.0, 1e-3);
  EXPECT_NEAR(c.pitch, 0.0, 1e-3);
  EXPECT_NEAR(c.thrust, kHoverThrust, 0.5);

  // 2. A reference 1 m ahead in +x: positive pitch, and a predicted path of N+1 poses.
  sendReference(1.0, 0.0, 1.6);
  c = exchange(odometry(ros::Time::now()));
  EXPECT_GT(c.pitch, 0.02);
  ros::WallDuration(0.1).sleep();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    EXPECT_EQ(last_path_.poses.size(), 21u);
    if (!last_path_.poses.empty()) {
      EXPECT_GT(last_path_.poses.back().pose.position.x, 0.1);
    }
  }

  // 3. Bad references never take over: NaN, outside the flight volume (behind the vehicle,
  //    which would pitch it backwards), wrong frame. The +x reference is held.
  sendReference(NAN, 0.0, 1.6);
  c = exchange(odometry(ros::Time::now()));
  EXPECT_GT(c.pitch, 0.02) << "NaN reference must be refused";
  sendReference(-100.0, 0.0, 1.6);
  c = exchange(odometry(ros::Time::now()));
  EXPECT_GT(c.pitch, 0.02) << "reference outside the flight volume must be refused";
  sendReference(-1.0, 0.0, 1.6, "firefly_test/base_link");
  c = exchange(odometry(ros::Time::now()));
  EXPECT_GT(c.pitch, 0.02) << "reference in another frame must be refused";
  EXPECT_TRUE(std::isfinite(c.roll) && std::isfinite(c.thrust));

  // 4. Bad trajectories: times not increasing, NaN, no transform. Still the +x reference.
  trajectory_msgs::MultiDOFJointTrajectory traj;
  traj.header.frame_id = "world";
  traj.header.stamp = ros::Time::now();
  traj.points.resize(2);
  for (auto& p : traj.points) {
    p.transforms.resize(1);
    p.transforms[0].translation.x = -2.0;
    p.transforms[0].translation.z = 1.6;
    p.transforms[0].rotation.w = 1.0;
  }
  traj.points[0].time_from_start = ros::Duration(1.0);
  traj.points[1].time_from_start = ros::Duration(0.5);
  traj_pub_.publish(traj);
  ros::WallDuration(0.05).sleep();
  traj.points[1].time_from_start = ros::Duration(2.0);
  traj.points[1].transforms[0].translation.y = NAN;
  traj_pub_.publish(traj);
  ros::WallDuration(0.05).sleep();
  traj.points[1].transforms[0].translation.y = 0.0;
  traj.points[1].transforms.clear();
  traj_pub_.publish(traj);
  ros::WallDuration(0.2).sleep();
  c = exchange(odometry(ros::Time::now()));
  EXPECT_GT(c.pitch, 0.02) << "bad trajectories must be refused";

  // 4b. Bad admittance couplings (the default MPC takes the admitted force as known): a NaN
  //     offset and a zero stamp are refused and counted; the command stays finite and the +x
  //     reference is still flown.
  passive_force_control::AdmittanceCoupling coupling;
  coupling.header.stamp = ros::Time::now();
  coupling.engaged = true;
  coupling.axis_enabled = {true, true, true};
  coupling.offset[0] = NAN;
  coupling.admitted_force[2] = INFINITY;
  coupling_pub_.publish(coupling);
  coupling.offset[0] = 0.0;
  coupling.admitted_force[2] = 0.0;
  coupling.header.stamp = ros::Time();
  coupling_pub_.publish(coupling);
  ros::WallDuration(0.1).sleep();
  c = exchange(odometry(ros::Time::now()));
  EXPECT_GT(c.pitch, 0.02) << "bad couplings must not move the vehicle off its reference";
  EXPECT_TRUE(std::isfinite(c.roll) && std::isfinite(c.pitch) && std::isfinite(c.thrust));

  // 5. NaN odometry and a non-unit quaternion: failsafe command (level, hover thrust).
  nav_msgs::Odometry bad = odometry(ros::Time::now());
  bad.twist.twist.linear.x = NAN;
  c = exchange(bad);
  EXPECT_EQ(c.roll, 0.0);
  EXPECT_EQ(c.pitch, 0.0);
  EXPECT_NEAR(c.thrust, kHoverThrust, 0.05);
  bad = odometry(ros::Time::now());
  bad.pose.pose.orientation.w = 0.5;
  c = exchange(bad);
  EXPECT_EQ(c.pitch, 0.0);

  // 6. Stale odometry (200 ms old): failsafe, never the MPC output.
  c = exchange(odometry(ros::Time::now() - ros::Duration(0.2)));
  EXPECT_EQ(c.pitch, 0.0);
  EXPECT_NEAR(c.thrust, kHoverThrust, 0.05);

  // 7. A good message brings the MPC back; a stamp that goes backwards is refused.
  const ros::Time good = ros::Time::now();
  c = exchange(odometry(good));
  EXPECT_GT(c.pitch, 0.02);
  c = exchange(odometry(good - ros::Duration(0.01)));
  EXPECT_EQ(c.pitch, 0.0);

  // 8. The stream stops: the timer keeps commanding level, hover thrust, then (after the
  //    0.5 s failsafe hover of the test launch) the slow-descent thrust.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.clear();
  }
  ros::WallDuration(1.5).sleep();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ASSERT_GT(commands_.size(), 30u) << "failsafe commands at ~50 Hz";
    bool saw_hover = false;
    for (const auto& f : commands_) {
      EXPECT_EQ(f.roll, 0.0);
      EXPECT_EQ(f.pitch, 0.0);
      EXPECT_EQ(f.yaw_rate, 0.0);
      if (std::abs(f.thrust - kHoverThrust) < 0.05) saw_hover = true;
      EXPECT_GE(f.thrust, 0.95 * kHoverThrust - 0.05);
    }
    EXPECT_TRUE(saw_hover);
    EXPECT_NEAR(commands_.back().thrust, 0.95 * kHoverThrust, 0.05);
  }

  // 9. Every case was counted.
  EXPECT_GE(diagnosticValue("rejected_reference"), 3.0);
  EXPECT_GE(diagnosticValue("rejected_trajectory"), 3.0);
  EXPECT_GE(diagnosticValue("rejected_odometry"), 2.0);
  EXPECT_GE(diagnosticValue("rejected_wrench"), 2.0) << "both bad couplings counted";
  EXPECT_GE(diagnosticValue("stale_odometry"), 1.0);
  EXPECT_GE(diagnosticValue("odometry_backwards"), 1.0);
  EXPECT_GT(diagnosticValue("failsafe_commands"), 30.0);
  EXPECT_EQ(diagnosticValue("fallback_count"), 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_linear_mpc_nodelet");
  return RUN_ALL_TESTS();
}
