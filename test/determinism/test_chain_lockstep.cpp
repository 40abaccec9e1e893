// The vehicle chain in lockstep (chain_lockstep.test): the node plays the bridge, one step at
// a time, and checks that each command stamped k came after the chain's reference stamped k.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <cmath>
#include <mutex>
#include <set>
#include <string>

#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/RotorSpeeds.h"

namespace {

// Hover rotor speed of config/firefly.yaml: sqrt(m g / (6 k_n)).
const double kHoverSpeed = std::sqrt((1.5 + 6 * 0.005) * 9.81 / (6 * 8.54858e-6));

class ChainLockstepTest : public ::testing::Test {
 protected:
  // The spinner's threads run callbacks that lock mutex_: stop them (join) and end the
  // subscriptions before the members are destroyed (mutex_ is destroyed before spinner_).
  void TearDown() override {
    spinner_.stop();
    for (ros::Subscriber* sub : {&cmd_sub_, &ref_sub_, &diag_sub_}) sub->shutdown();
  }

  void SetUp() override {
    odom_pub_ = nh_.advertise<nav_msgs::Odometry>("odometry", 10);
    rotor_pub_ = nh_.advertise<passive_force_control::RotorSpeeds>("rotor_speeds", 10);
    desired_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("desired_pose", 1, true);
    cmd_sub_ = nh_.subscribe("command/attitude_thrust", 100, &ChainLockstepTest::onCommand, this);
    ref_sub_ = nh_.subscribe("reference", 100, &ChainLockstepTest::onReference, this);
    diag_sub_ = nh_.subscribe("/diagnostics", 10, &ChainLockstepTest::onDiagnostics, this);
    spinner_.start();
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
    // One connection per process: the three nodelets share the manager's.
    while ((odom_pub_.getNumSubscribers() == 0 || rotor_pub_.getNumSubscribers() == 0 ||
            desired_pub_.getNumSubscribers() == 0 || cmd_sub_.getNumPublishers() == 0 ||
            ref_sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
    }
    ASSERT_GT(cmd_sub_.getNumPublishers(), 0U);
    ASSERT_GT(ref_sub_.getNumPublishers(), 0U);
    ros::WallDuration(0.5).sleep();  // every nodelet's subscriptions are up (onInit has ended)
  }

  void onCommand(const passive_force_control::AttitudeThrustConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    commands_.insert(msg->header.stamp.toNSec());
  }
  void onReference(const geometry_msgs::PoseStampedConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    references_.insert(msg->header.stamp.toNSec());
  }
  void onDiagnostics(const diagnostic_msgs::DiagnosticArrayConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : msg->status) {
      if (s.name.find("linear mpc") != std::string::npos) mpc_diag_ = s;
    }
  }

  // One bridge step: rotor speeds and odometry stamped `stamp`, then the command of that stamp
  // (within `wait` wall seconds), as a lockstep world waits for it.
  bool step(const ros::Time& stamp, double wait) {
    passive_force_control::RotorSpeeds r;
    r.header.stamp = stamp;
    r.angular_velocities.assign(6, kHoverSpeed);
    nav_msgs::Odometry o;
    o.header.stamp = stamp;
    o.header.frame_id = "world";
    o.child_frame_id = "firefly_test/base_link";
    o.pose.pose.position.z = 1.0;
    o.pose.pose.orientation.w = 1.0;
    odom_pub_.publish(o);  // the bridge's order: state, then rotor speeds
    rotor_pub_.publish(r);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(wait);
    while (ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (commands_.count(stamp.toNSec())) return true;
      }
      ros::WallDuration(0.0005).sleep();
    }
    return false;
  }

  double diagnosticValue(const std::string& key) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(3.5);
    ros::WallDuration(1.1).sleep();  // diagnostics come at 1 Hz
    while (ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& kv : mpc_diag_.values) {
          if (kv.key == key) return kv.value == "True" ? 1.0 : std::stod(kv.value);
        }
      }
      ros::WallDuration(0.05).sleep();
    }
    ADD_FAILURE() << "no diagnostics value " << key;
    return -1.0;
  }

  ros::NodeHandle nh_;
  ros::AsyncSpinner spinner_{2};
  ros::Publisher odom_pub_, rotor_pub_, desired_pub_;
  ros::Subscriber cmd_sub_, ref_sub_, diag_sub_;
  std::mutex mutex_;
  std::set<std::uint64_t> commands_, references_;
  diagnostic_msgs::DiagnosticStatus mpc_diag_;
};

TEST_F(ChainLockstepTest, EveryStepPairedThenBoundedFallback) {
  geometry_msgs::PoseStamped desired;
  desired.header.frame_id = "world";
  desired.pose.position.z = 1.0;
  desired.pose.orientation.w = 1.0;
  desired_pub_.publish(desired);
  constexpr int kSteps = 150;
  std::set<std::uint64_t> stamps;
  ros::Time last;
  for (int k = 0; k < kSteps; ++k) {
    const ros::Time stamp = ros::Time::now();
    ASSERT_TRUE(step(stamp, 2.0)) << "no command for step " << k;
    stamps.insert(stamp.toNSec());
    last = stamp;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    // The admittance answered every step with a reference of its stamp (before or after the
    // first wrench, valid estimate or not).
    for (const std::uint64_t s : stamps) EXPECT_EQ(references_.count(s), 1U) << s;
  }
  EXPECT_EQ(diagnosticValue("chain_wait_for_reference"), 1.0);
  EXPECT_EQ(diagnosticValue("chain_paired"), kSteps);
  EXPECT_EQ(diagnosticValue("chain_reference_timeouts"), 0.0);

  // A re-sent old step (stamp not increasing): the estimator ends it with a status the
  // admittance takes as a repeat, so no reference comes; the MPC answers it after its bounded
  // wait (counted), with the failsafe for backwards odometry, and the chain goes on.
  const ros::Time old = last - ros::Duration(0.05);
  EXPECT_TRUE(step(old, 5.0)) << "the broken step got no command";
  EXPECT_EQ(diagnosticValue("chain_reference_timeouts"), 1.0);
  for (int k = 0; k < 10; ++k) ASSERT_TRUE(step(ros::Time::now(), 2.0)) << "after the fault " << k;
  EXPECT_EQ(diagnosticValue("chain_paired"), kSteps + 10);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_chain_lockstep");
  return RUN_ALL_TESTS();
}
