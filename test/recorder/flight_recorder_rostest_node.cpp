// rostest: the FlightRecorder nodelet in a real nodelet manager (nodelet::Loader, the class the
// `nodelet manager` executable runs, hosted by this gtest process). Publishers in the same
// process send N messages of four types as fast as they can; after ~close the bag must hold
// exactly N of each, with the published contents and the header stamps. Bad inputs (unknown
// type, empty list, unwritable path, no bag file) are refused at load: ERROR diagnostic naming
// the reason, nothing subscribed.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/loader.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <std_msgs/Float64MultiArray.h>
#include <std_srvs/Trigger.h>

#include <boost/make_shared.hpp>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "../support/refusal_watch.h"
#include "passive_force_control/RotorSpeeds.h"

using namespace passive_force_control;
namespace fs = std::filesystem;

namespace {

constexpr int kN = 3000;  // messages per topic

std::string tempDir() {
  char pattern[] = "/tmp/pfc_recorder_test_XXXXXX";
  const char* d = mkdtemp(pattern);
  return d ? std::string(d) : std::string();
}

void setBase(const std::string& name) {
  ros::param::del(name);
  ros::param::set(name + "/config_file",
                  std::string(PFC_SOURCE_DIR) + "/config/flight_recorder.yaml");
}

template <class Pub>
bool waitForSubscribers(const std::vector<Pub*>& pubs, double timeout) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
  while (ros::WallTime::now() < deadline) {
    bool all = true;
    for (const auto* p : pubs) all = all && p->getNumSubscribers() > 0;
    if (all) return true;
    ros::WallDuration(0.01).sleep();
  }
  return false;
}

TEST(FlightRecorder, RecordsExactlyEveryMessageOfEveryType) {
  ros::NodeHandle nh;
  const std::string dir = tempDir();
  ASSERT_FALSE(dir.empty());
  const std::string bag_file = dir + "/not/yet/there/flight.bag";  // folders are created
  const std::string name = ros::names::resolve("recorder");
  setBase(name);
  ros::param::set(name + "/bag_file", bag_file);
  XmlRpc::XmlRpcValue topics;
  topics[0] = "odometry:nav_msgs/Odometry";
  topics[1] = "external_wrench:geometry_msgs/WrenchStamped";
  topics[2] = "rotor_speeds:passive_force_control/RotorSpeeds";
  topics[3] = "/ground_truth/wire_tensions:std_msgs/Float64MultiArray";
  ros::param::set(name + "/topics", topics);
  // roscpp's own per-subscription queue must hold a burst this test sends unthrottled.
  XmlRpc::XmlRpcValue overrides;
  overrides["flight_recorder"]["subscriber_queue_size"] = kN;
  overrides["flight_recorder"]["queue_capacity"] = 4 * kN;
  ros::param::set(name + "/overrides", overrides);

  ros::Publisher odometry_pub = nh.advertise<nav_msgs::Odometry>("odometry", 10);
  ros::Publisher wrench_pub = nh.advertise<geometry_msgs::WrenchStamped>("external_wrench", 10);
  ros::Publisher rotor_pub = nh.advertise<RotorSpeeds>("rotor_speeds", 10);
  ros::Publisher tension_pub =
      nh.advertise<std_msgs::Float64MultiArray>("/ground_truth/wire_tensions", 10);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  nodelet::Loader manager(false);
  ASSERT_TRUE(manager.load(name, "passive_force_control/FlightRecorder", nodelet::M_string(),
                           nodelet::V_string()));
  ASSERT_TRUE(waitForSubscribers<ros::Publisher>(
      {&odometry_pub, &wrench_pub, &rotor_pub, &tension_pub}, 10.0))
      << "the recorder did not subscribe every topic";

  for (int k = 0; k < kN; ++k) {
    const ros::Time stamp(100.0 + 0.01 * k);
    auto odometry = boost::make_shared<nav_msgs::Odometry>();
    odometry->header.stamp = stamp;
    odometry->header.frame_id = "world";
    odometry->child_frame_id = "firefly1/base_link";
    odometry->pose.pose.position.x = k;
    odometry->twist.twist.angular.z = -0.5 * k;
    odometry_pub.publish(nav_msgs::Odometry::ConstPtr(odometry));
    auto wrench = boost::make_shared<geometry_msgs::WrenchStamped>();
    // The first has no stamp: rosbag cannot file t = 0, the recorder files it at TIME_MIN.
    wrench->header.stamp = k == 0 ? ros::Time() : stamp;
    wrench->wrench.force.z = 2.0 * k;
    wrench_pub.publish(geometry_msgs::WrenchStamped::ConstPtr(wrench));
    auto rotor = boost::make_shared<RotorSpeeds>();
    rotor->header.stamp = stamp;
    rotor->angular_velocities.assign(6, 400.0 + k);
    rotor_pub.publish(RotorSpeeds::ConstPtr(rotor));
    auto tension = boost::make_shared<std_msgs::Float64MultiArray>();
    tension->data = {static_cast<double>(k), 1.0};
    tension_pub.publish(std_msgs::Float64MultiArray::ConstPtr(tension));
  }

  // ~close drains the queue and closes the bag; the answer reports what was written.
  ros::ServiceClient close = nh.serviceClient<std_srvs::Trigger>(name + "/close");
  ASSERT_TRUE(close.waitForExistence(ros::Duration(10.0)));
  ros::WallDuration(1.0).sleep();  // the callbacks of the burst run on the manager's threads
  std_srvs::Trigger trigger;
  ASSERT_TRUE(close.call(trigger));
  EXPECT_TRUE(trigger.response.success) << trigger.response.message;
  EXPECT_NE(trigger.response.message.find(std::to_string(4 * kN) + " messages"), std::string::npos)
      << trigger.response.message;
  EXPECT_FALSE(fs::exists(bag_file + ".active"));
  ASSERT_TRUE(fs::exists(bag_file));

  rosbag::Bag bag(bag_file, rosbag::bagmode::Read);
  rosbag::View view(bag);
  std::map<std::string, int> count;
  std::map<std::string, int> in_order;
  const std::string odometry_topic = ros::names::resolve("odometry");
  const std::string wrench_topic = ros::names::resolve("external_wrench");
  const std::string rotor_topic = ros::names::resolve("rotor_speeds");
  for (const rosbag::MessageInstance& m : view) {
    const std::string& topic = m.getTopic();
    const int k = count[topic]++;
    const ros::Time stamp(100.0 + 0.01 * k);
    if (auto o = m.instantiate<nav_msgs::Odometry>()) {
      EXPECT_EQ(topic, odometry_topic);
      in_order[topic] += o->pose.pose.position.x == k && o->twist.twist.angular.z == -0.5 * k &&
                         o->child_frame_id == "firefly1/base_link" && m.getTime() == stamp &&
                         o->header.stamp == stamp;
    } else if (auto w = m.instantiate<geometry_msgs::WrenchStamped>()) {
      EXPECT_EQ(topic, wrench_topic);
      const ros::Time expected = k == 0 ? ros::TIME_MIN : stamp;
      in_order[topic] += w->wrench.force.z == 2.0 * k && m.getTime() == expected;
    } else if (auto r = m.instantiate<RotorSpeeds>()) {
      EXPECT_EQ(topic, rotor_topic);
      in_order[topic] += r->angular_velocities.size() == 6 &&
                         r->angular_velocities[5] == 400.0 + k && m.getTime() == stamp;
    } else if (auto t = m.instantiate<std_msgs::Float64MultiArray>()) {
      EXPECT_EQ(topic, "/ground_truth/wire_tensions");
      // Headerless: filed at its receive time; the contents are still checked.
      in_order[topic] += t->data.size() == 2 && t->data[0] == k;
    } else {
      ADD_FAILURE() << "unexpected type " << m.getDataType() << " on " << topic;
    }
  }
  for (const std::string& topic :
       {odometry_topic, wrench_topic, rotor_topic, std::string("/ground_truth/wire_tensions")}) {
    EXPECT_EQ(count[topic], kN) << topic;
    EXPECT_EQ(in_order[topic], kN) << topic << ": contents or stamps differ from what was sent";
  }
  bag.close();
  spinner.stop();
  manager.clear();
  fs::remove_all(dir);
}

// Loads a recorder with `name`'s params already set and expects a refusal naming `expected`.
void expectRefused(const std::string& name, const std::string& expected) {
  ros::NodeHandle nh;
  const std::string status_name = "flight recorder " + name;
  passive_force_control::test::RefusalWatch watch(nh, status_name);
  ros::Publisher probe = nh.advertise<nav_msgs::Odometry>("odometry", 1);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ros::WallDuration(0.5).sleep();  // the diagnostics subscription connects first
  nodelet::Loader manager(false);
  ASSERT_TRUE(manager.load(name, "passive_force_control/FlightRecorder", nodelet::M_string(),
                           nodelet::V_string()));
  const passive_force_control::test::RefusalWatch::Report report = watch.waitForReport(10.0);
  ASSERT_TRUE(report.seen) << "no diagnostics from " << status_name;
  EXPECT_EQ(report.level, diagnostic_msgs::DiagnosticStatus::ERROR);
  EXPECT_EQ(report.message, "configuration refused");
  EXPECT_NE(report.error.find(expected), std::string::npos) << report.error;
  EXPECT_EQ(probe.getNumSubscribers(), 0u) << "a refused recorder subscribed";
  spinner.stop();
  manager.clear();
}

TEST(FlightRecorder, UnknownTopicTypeIsRefused) {
  const std::string name = ros::names::resolve("recorder_unknown_type");
  setBase(name);
  ros::param::set(name + "/bag_file", std::string("/tmp/pfc_recorder_unknown_type.bag"));
  ros::param::set(name + "/topics", std::string("odometry:sensor_msgs/NavSatFix"));
  expectRefused(name, "'sensor_msgs/NavSatFix' of 'odometry' is not one the recorder knows");
  EXPECT_FALSE(fs::exists("/tmp/pfc_recorder_unknown_type.bag.active"));
}

TEST(FlightRecorder, EmptyTopicListIsRefused) {
  const std::string name = ros::names::resolve("recorder_empty");
  setBase(name);
  ros::param::set(name + "/bag_file", std::string("/tmp/pfc_recorder_empty.bag"));
  XmlRpc::XmlRpcValue empty;
  empty.setSize(0);
  ros::param::set(name + "/topics", empty);
  expectRefused(name, "recorder_empty/topics': is empty");
}

TEST(FlightRecorder, NoTopicsAtAllIsRefused) {
  const std::string name = ros::names::resolve("recorder_none");
  setBase(name);  // the base file's list is empty and nothing fills it
  ros::param::set(name + "/bag_file", std::string("/tmp/pfc_recorder_none.bag"));
  expectRefused(name, "'flight_recorder.topics': is empty");
}

TEST(FlightRecorder, UnwritablePathIsRefused) {
  const std::string dir = tempDir();
  ASSERT_FALSE(dir.empty());
  const std::string file = dir + "/a_file";
  std::ofstream(file) << "not a folder\n";
  // Even root cannot create a folder below a regular file.
  const std::string name = ros::names::resolve("recorder_unwritable");
  setBase(name);
  ros::param::set(name + "/bag_file", file + "/flight.bag");
  ros::param::set(name + "/topics", std::string("odometry:nav_msgs/Odometry"));
  expectRefused(name, "cannot create the folder of " + file + "/flight.bag");
  fs::remove_all(dir);
}

TEST(FlightRecorder, MissingBagFileIsRefused) {
  const std::string name = ros::names::resolve("recorder_no_bag");
  setBase(name);
  ros::param::set(name + "/topics", std::string("odometry:nav_msgs/Odometry"));
  expectRefused(name, "'flight_recorder.bag_file': missing");
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "flight_recorder_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
