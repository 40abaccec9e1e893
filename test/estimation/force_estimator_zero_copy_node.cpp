// rostest: zero-copy proof. This gtest process IS a nodelet manager (nodelet::Loader, the class
// the `nodelet manager` executable runs) and loads the real ForceEstimator plugin through
// pluginlib. With ~publish_debug_addresses the estimator publishes the address of every
// external_wrench object it publishes and keeps those objects alive, so no other object can
// have that address. A ConstPtr subscriber in the same process that receives pointers with
// exactly those addresses therefore received the very objects that were published: no
// serialization, no copy. Negative control: a subscriber asking for a mutable message forces
// roscpp to copy; its addresses must never match.

#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <std_msgs/UInt64.h>

#include <boost/make_shared.hpp>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "passive_force_control/RotorSpeeds.h"
#include "synthetic_flight.h"

using namespace passive_force_control;

namespace {

TEST(ForceEstimatorZeroCopy, SameProcessSubscriberGetsThePublishedObject) {
  ros::NodeHandle nh;
  const std::string root(PFC_SOURCE_DIR);
  const std::string name = ros::names::resolve("force_estimator");
  ros::param::set(name + "/config_file", root + "/config/force_estimator.yaml");
  ros::param::set(name + "/vehicle_config", root + "/config/firefly.yaml");
  ros::param::set(name + "/mav_name", std::string("zero_copy"));
  ros::param::set(name + "/publish_debug_addresses", true);

  std::mutex mutex;
  std::vector<geometry_msgs::WrenchStamped::ConstPtr> received;  // held: objects stay alive
  std::vector<boost::shared_ptr<geometry_msgs::WrenchStamped>> copies;
  std::vector<std::uint64_t> published;
  ros::Subscriber wrench_sub = nh.subscribe<geometry_msgs::WrenchStamped>(
      "external_wrench", 1000, [&](const geometry_msgs::WrenchStamped::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        received.push_back(m);
      });
  using MutableCallback =
      boost::function<void(const boost::shared_ptr<geometry_msgs::WrenchStamped>&)>;
  ros::Subscriber copy_sub = nh.subscribe<geometry_msgs::WrenchStamped,
                                          const boost::shared_ptr<geometry_msgs::WrenchStamped>&>(
      "external_wrench", 1000,
      MutableCallback([&](const boost::shared_ptr<geometry_msgs::WrenchStamped>& m) {
        std::lock_guard<std::mutex> lock(mutex);
        copies.push_back(m);
      }));
  ros::Subscriber address_sub = nh.subscribe<std_msgs::UInt64>(
      name + "/debug/external_wrench_address", 1000, [&](const std_msgs::UInt64::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        published.push_back(m->data);
      });
  ros::Publisher odometry_pub = nh.advertise<nav_msgs::Odometry>("odometry", 100);
  ros::Publisher rotor_pub = nh.advertise<RotorSpeeds>("rotor_speeds", 100);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  nodelet::Loader manager(false);  // a nodelet manager without its ROS services
  ASSERT_TRUE(manager.load(name, "passive_force_control/ForceEstimator", nodelet::M_string(),
                           nodelet::V_string()))
      << "pluginlib could not load passive_force_control/ForceEstimator";
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while ((odometry_pub.getNumSubscribers() == 0 || wrench_sub.getNumPublishers() == 0) &&
         ros::WallTime::now() < deadline) {
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(odometry_pub.getNumSubscribers(), 0u);

  const auto vehicle = model::FireflyParameters::fromYamlFile(root + "/config/firefly.yaml");
  test::SyntheticFlight flight(vehicle, test::Trajectory::kHover, test::stepProfile({}), 3);
  for (int k = 0; k < 300; ++k) {
    const test::FlightFrame f = flight.next();
    auto rotor = boost::make_shared<RotorSpeeds>();
    rotor->header.stamp = ros::Time(50.0 + f.time);
    rotor->angular_velocities.assign(f.rotor_speeds.data(), f.rotor_speeds.data() + 6);
    rotor_pub.publish(RotorSpeeds::ConstPtr(rotor));
    ros::WallDuration(0.002).sleep();
    auto odometry = boost::make_shared<nav_msgs::Odometry>();
    odometry->header.stamp = rotor->header.stamp;
    odometry->header.frame_id = "world";
    odometry->child_frame_id = "zero_copy/base_link";
    odometry->pose.pose.position.x = f.odometry.position.x();
    odometry->pose.pose.position.y = f.odometry.position.y();
    odometry->pose.pose.position.z = f.odometry.position.z();
    odometry->pose.pose.orientation.w = f.odometry.orientation.w();
    odometry->pose.pose.orientation.x = f.odometry.orientation.x();
    odometry->pose.pose.orientation.y = f.odometry.orientation.y();
    odometry->pose.pose.orientation.z = f.odometry.orientation.z();
    odometry->twist.twist.linear.x = f.body_velocity.x();
    odometry->twist.twist.linear.y = f.body_velocity.y();
    odometry->twist.twist.linear.z = f.body_velocity.z();
    odometry->twist.twist.angular.x = f.odometry.angular_velocity.x();
    odometry->twist.twist.angular.y = f.odometry.angular_velocity.y();
    odometry->twist.twist.angular.z = f.odometry.angular_velocity.z();
    odometry_pub.publish(nav_msgs::Odometry::ConstPtr(odometry));
    ros::WallDuration(0.003).sleep();
  }
  ros::WallDuration(0.5).sleep();

  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_GT(published.size(), 200u) << "the estimator published too few wrenches";
  std::set<std::uint64_t> received_addresses, copy_addresses;
  for (const auto& m : received)
    received_addresses.insert(reinterpret_cast<std::uintptr_t>(m.get()));
  for (const auto& m : copies) copy_addresses.insert(reinterpret_cast<std::uintptr_t>(m.get()));
  EXPECT_EQ(received_addresses.size(), received.size());  // distinct live objects
  int same_object = 0;
  for (std::uint64_t a : published) {
    same_object += received_addresses.count(a);
    EXPECT_EQ(copy_addresses.count(a), 0u) << "a mutable subscriber got the original";
  }
  // Every published wrench reached the ConstPtr subscriber as the same object.
  EXPECT_EQ(same_object, static_cast<int>(published.size()));
  EXPECT_EQ(received.size(), published.size());
  // The instrument can see a copy: the mutable subscriber got as many messages, all copies.
  EXPECT_EQ(copies.size(), published.size());
  spinner.stop();
  manager.clear();
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "force_estimator_zero_copy");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
