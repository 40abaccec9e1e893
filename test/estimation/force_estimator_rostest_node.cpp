// rostest: a real nodelet manager runs the ForceEstimator; this node plays a synthetic flight
// with a known force profile on `odometry` / `rotor_speeds` (body twist, nav_msgs convention)
// and checks that (1) the published wrench converges to the profile and (2) every published
// wrench and covariance equals, bit for bit, what the core library computes from the same
// messages (the wrapper adds no math). Bad messages are played too and must be counted.

#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>

#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/WrenchStamped.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "passive_force_control/ForceEstimatorStatus.h"
#include "passive_force_control/RotorSpeeds.h"
#include "passive_force_control/WrenchCovarianceStamped.h"
#include "passive_force_control/estimation/usque_force_estimator.h"
#include "synthetic_flight.h"

using namespace passive_force_control;

namespace {

const Eigen::Vector3d kForce(2.0, -1.0, 1.5);  // N, world, applied from kPullStart on
constexpr double kTorque = 0.1;                // N m about z_B
constexpr double kPullStart = 2.0;
constexpr double kDuration = 8.0;
constexpr double kStampOffset = 100.0;  // s: stamps are simulated time, not the wall clock

std::int64_t nanoseconds(double flight_time) {
  return static_cast<std::int64_t>(ros::Time(kStampOffset + flight_time).toNSec());
}

struct Received {
  std::mutex mutex;
  std::map<std::int64_t, Eigen::Vector4d> wrench;  // by stamp [ns]
  std::map<std::int64_t, std::array<double, 16>> covariance;
  ForceEstimatorStatus last_status;
  int status_count = 0;
  std::map<std::int64_t, std::uint64_t> rotor_handled;  // odometry stamp -> rotor msgs handled
  std::map<std::string, std::string> diagnostics;       // key -> value of our latest entry
  std::uint8_t diagnostics_level = 255;
  ros::WallTime diagnostics_time;
};

// The conversion the nodelet does: message fields -> core measurement.
estimation::OdometryMeasurement fromMessage(const nav_msgs::Odometry& msg) {
  const auto& p = msg.pose.pose;
  const auto& t = msg.twist.twist;
  return estimation::measurementFromBodyTwist(
      msg.header.stamp.toSec(), Eigen::Vector3d(p.position.x, p.position.y, p.position.z),
      Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z),
      Eigen::Vector3d(t.linear.x, t.linear.y, t.linear.z),
      Eigen::Vector3d(t.angular.x, t.angular.y, t.angular.z));
}

nav_msgs::Odometry toMessage(const test::FlightFrame& f, const std::string& mav) {
  nav_msgs::Odometry m;
  m.header.stamp = ros::Time(kStampOffset + f.time);
  m.header.frame_id = "world";
  m.child_frame_id = mav + "/base_link";
  m.pose.pose.position.x = f.odometry.position.x();
  m.pose.pose.position.y = f.odometry.position.y();
  m.pose.pose.position.z = f.odometry.position.z();
  m.pose.pose.orientation.w = f.odometry.orientation.w();
  m.pose.pose.orientation.x = f.odometry.orientation.x();
  m.pose.pose.orientation.y = f.odometry.orientation.y();
  m.pose.pose.orientation.z = f.odometry.orientation.z();
  m.twist.twist.linear.x = f.body_velocity.x();
  m.twist.twist.linear.y = f.body_velocity.y();
  m.twist.twist.linear.z = f.body_velocity.z();
  m.twist.twist.angular.x = f.odometry.angular_velocity.x();
  m.twist.twist.angular.y = f.odometry.angular_velocity.y();
  m.twist.twist.angular.z = f.odometry.angular_velocity.z();
  return m;
}

TEST(ForceEstimatorNodelet, ConvergesToTheKnownForceAndEqualsTheCoreLibrary) {
  ros::NodeHandle nh, pnh("~");
  std::string config_file, vehicle_config, mav;
  ASSERT_TRUE(pnh.getParam("config_file", config_file));
  ASSERT_TRUE(pnh.getParam("vehicle_config", vehicle_config));
  pnh.param<std::string>("mav_name", mav, "firefly1");
  const int seed = pnh.param("seed", 7);
  const auto vehicle = model::FireflyParameters::fromYamlFile(vehicle_config);
  estimation::UsqueForceEstimator core(
      vehicle, estimation::ForceEstimatorParameters::fromYamlFile(config_file));

  Received rx;
  auto on_wrench = [&rx](const geometry_msgs::WrenchStamped::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(rx.mutex);
    EXPECT_EQ(m->header.frame_id, "world");
    EXPECT_EQ(m->wrench.torque.x, 0.0);
    EXPECT_EQ(m->wrench.torque.y, 0.0);
    rx.wrench[m->header.stamp.toNSec()] = Eigen::Vector4d(m->wrench.force.x, m->wrench.force.y,
                                                          m->wrench.force.z, m->wrench.torque.z);
  };
  auto on_covariance = [&rx](const WrenchCovarianceStamped::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(rx.mutex);
    std::array<double, 16> c;
    std::copy(m->covariance.begin(), m->covariance.end(), c.begin());
    rx.covariance[m->header.stamp.toNSec()] = c;
  };
  auto on_status = [&rx](const ForceEstimatorStatus::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(rx.mutex);
    rx.last_status = *m;
    ++rx.status_count;
    rx.rotor_handled[m->header.stamp.toNSec()] =
        m->rotor_speeds_accepted + m->rotor_speeds_rejected;
  };
  ros::Subscriber s1 =
      nh.subscribe<geometry_msgs::WrenchStamped>("external_wrench", 1000, on_wrench);
  ros::Subscriber s2 =
      nh.subscribe<WrenchCovarianceStamped>("external_wrench_covariance", 1000, on_covariance);
  ros::Subscriber s3 =
      nh.subscribe<ForceEstimatorStatus>("force_estimator_status", 1000, on_status);
  auto on_diagnostics = [&rx](const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(rx.mutex);
    for (const auto& status : m->status) {
      if (status.name.find("force estimator") == std::string::npos) continue;
      rx.diagnostics.clear();
      for (const auto& kv : status.values) rx.diagnostics[kv.key] = kv.value;
      rx.diagnostics_level = status.level;
      rx.diagnostics_time = ros::WallTime::now();
    }
  };
  ros::Subscriber s4 =
      nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 100, on_diagnostics);
  ros::Publisher odometry_pub = nh.advertise<nav_msgs::Odometry>("odometry", 100);
  ros::Publisher rotor_pub = nh.advertise<RotorSpeeds>("rotor_speeds", 100);
  ros::AsyncSpinner spinner(2);
  spinner.start();

  // Wait for the nodelet (loaded by the manager) to connect both ways.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while ((odometry_pub.getNumSubscribers() == 0 || rotor_pub.getNumSubscribers() == 0 ||
          s1.getNumPublishers() == 0 || s2.getNumPublishers() == 0 || s3.getNumPublishers() == 0) &&
         ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GT(odometry_pub.getNumSubscribers(), 0u) << "ForceEstimator did not subscribe";
  ASSERT_GT(s1.getNumPublishers(), 0u) << "ForceEstimator does not publish external_wrench";
  ros::WallDuration(0.5).sleep();

  model::ExternalWrench pull;
  pull.force = kForce;
  pull.yaw_torque = kTorque;
  test::SyntheticFlight flight(vehicle, test::Trajectory::kHover,
                               test::stepProfile({{kPullStart, 1e9, pull}}),
                               static_cast<unsigned>(seed));
  std::vector<RotorSpeeds::ConstPtr> rotors;
  std::vector<nav_msgs::Odometry::ConstPtr> odometries;
  const int frames = static_cast<int>(kDuration / test::SyntheticFlight::kSamplePeriod);
  int bad_odometry = 0, bad_rotor = 0;
  for (int k = 0; k < frames && ros::ok(); ++k) {
    const test::FlightFrame f = flight.next();
    auto rotor = boost::make_shared<RotorSpeeds>();
    rotor->header.stamp = ros::Time(kStampOffset + f.time);
    rotor->angular_velocities.assign(f.rotor_speeds.data(), f.rotor_speeds.data() + 6);
    auto odometry = boost::make_shared<nav_msgs::Odometry>(toMessage(f, mav));
    // Bad input through ROS as well: both sides must refuse it identically.
    if (k == 350) {
      odometry->pose.pose.position.y = std::numeric_limits<double>::quiet_NaN();
      ++bad_odometry;
    }
    if (k == 420) {
      rotor->angular_velocities.resize(5);
      ++bad_rotor;
    }
    rotors.push_back(rotor);
    rotor_pub.publish(rotors.back());
    ros::WallDuration(0.004).sleep();  // rotor speeds k usually arrive before odometry k
    odometries.push_back(odometry);
    odometry_pub.publish(odometries.back());
    ros::WallDuration(0.006).sleep();  // 100 Hz
  }
  // Let the last messages arrive.
  const std::int64_t last_key = odometries.back()->header.stamp.toNSec();
  const ros::WallTime drain = ros::WallTime::now() + ros::WallDuration(5.0);
  while (ros::WallTime::now() < drain) {
    {
      std::lock_guard<std::mutex> lock(rx.mutex);
      if (rx.covariance.count(last_key) > 0 && rx.rotor_handled.count(last_key) > 0) break;
    }
    ros::WallDuration(0.05).sleep();
  }
  ros::WallDuration(0.2).sleep();

  // The core on the same messages in the order the nodelet handled them. ROS orders messages
  // per topic, not across the two: on a loaded machine odometry k may be handled before rotor
  // speeds k. Each odometry's status says how many rotor messages had been handled by then.
  std::map<std::int64_t, Eigen::Vector4d> expected_wrench;
  std::map<std::int64_t, std::array<double, 16>> expected_covariance;
  int reordered = 0;
  std::size_t next_rotor = 0;
  for (std::size_t k = 0; k < odometries.size(); ++k) {
    const auto& odometry = odometries[k];
    const std::int64_t key = odometry->header.stamp.toNSec();
    std::size_t handled = k + 1;  // no status (none is lost at this rate): the publish order
    {
      std::lock_guard<std::mutex> lock(rx.mutex);
      const auto it = rx.rotor_handled.find(key);
      if (it != rx.rotor_handled.end()) handled = static_cast<std::size_t>(it->second);
    }
    reordered += handled != k + 1;
    for (; next_rotor < handled && next_rotor < rotors.size(); ++next_rotor) {
      const auto& rotor = rotors[next_rotor];
      core.addRotorSpeeds(rotor->header.stamp.toSec(), rotor->angular_velocities.data(),
                          rotor->angular_velocities.size());
    }
    if (core.addOdometry(fromMessage(*odometry)) == estimation::InputVerdict::kAccepted &&
        core.initialized()) {
      if (core.valid()) {
        expected_wrench[key] = Eigen::Vector4d(core.wrench().force.x(), core.wrench().force.y(),
                                               core.wrench().force.z(), core.wrench().yaw_torque);
      }
      const auto c = core.wrenchCovariance();
      std::array<double, 16> flat;
      for (int r = 0; r < 4; ++r) {
        for (int j = 0; j < 4; ++j) flat[4 * r + j] = c(r, j);
      }
      expected_covariance[key] = flat;
    }
  }
  std::printf(
      "[force_estimator_rostest] %d of %zu odometry messages handled with another number "
      "of rotor messages than published before them\n",
      reordered, odometries.size());

  // One more diagnostics period so that the report includes the whole flight.
  const ros::WallTime flight_end = ros::WallTime::now();
  const ros::WallTime diagnostics_deadline = flight_end + ros::WallDuration(3.0);
  while (ros::WallTime::now() < diagnostics_deadline) {
    {
      std::lock_guard<std::mutex> lock(rx.mutex);
      if (rx.diagnostics_time > flight_end) break;
    }
    ros::WallDuration(0.05).sleep();
  }

  std::lock_guard<std::mutex> lock(rx.mutex);
  // Diagnostics: counters of what was refused, validity.
  ASSERT_FALSE(rx.diagnostics.empty()) << "no force estimator entry on /diagnostics";
  EXPECT_EQ(rx.diagnostics["odometry rejected: NaN/Inf"], "1");
  EXPECT_EQ(rx.diagnostics["rotor_speeds rejected: size"], "1");
  EXPECT_EQ(rx.diagnostics["validity"], "valid");
  EXPECT_EQ(rx.diagnostics["cholesky failures"], "0");
  EXPECT_EQ(rx.diagnostics.count("odometry rate [Hz]"), 1u);
  EXPECT_NE(rx.diagnostics_level, diagnostic_msgs::DiagnosticStatus::ERROR);

  // (2) The wrapper adds no math: identical numbers for identical messages. The replay above
  // assumes the nodelet got every message (roscpp's subscriber queue drops silently).
  ASSERT_EQ(rx.last_status.odometry_accepted + rx.last_status.odometry_rejected, odometries.size())
      << "odometry lost before the nodelet: the exact comparison would not be like for like";
  ASSERT_EQ(rx.last_status.rotor_speeds_accepted + rx.last_status.rotor_speeds_rejected,
            rotors.size())
      << "rotor speeds lost before the nodelet: the exact comparison would not be like for like";
  ASSERT_GT(expected_wrench.size(), 500u);
  EXPECT_GE(rx.wrench.size(), expected_wrench.size() * 95 / 100) << "wrench messages lost";
  int compared = 0;
  for (const auto& [key, w] : rx.wrench) {
    const auto it = expected_wrench.find(key);
    ASSERT_NE(it, expected_wrench.end()) << "published while the core says invalid, stamp " << key;
    for (int i = 0; i < 4; ++i) ASSERT_EQ(w[i], it->second[i]) << "stamp " << key << " i " << i;
    ++compared;
  }
  for (const auto& [key, c] : rx.covariance) {
    const auto it = expected_covariance.find(key);
    ASSERT_NE(it, expected_covariance.end()) << "stamp " << key;
    for (int i = 0; i < 16; ++i) ASSERT_EQ(c[i], it->second[i]) << "stamp " << key;
  }
  EXPECT_GT(compared, 500);

  // (1) Convergence to the known profile: mean over the last 3 s within 10 % per axis.
  Eigen::Vector4d mean = Eigen::Vector4d::Zero();
  int n = 0;
  for (const auto& [key, w] : rx.wrench) {
    if (key >= nanoseconds(kDuration - 3.0)) {
      mean += w;
      ++n;
    }
  }
  ASSERT_GT(n, 200);
  mean /= n;
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(mean[i], kForce[i], 0.1 * std::abs(kForce[i])) << i;
  EXPECT_NEAR(mean[3], kTorque, 0.1 * kTorque);
  // Before the pull, the estimate is near zero.
  for (const auto& [key, w] : rx.wrench) {
    if (key < nanoseconds(kPullStart) && key > nanoseconds(1.0)) {
      EXPECT_LT(w.head<3>().norm(), 0.6) << "stamp " << key;
    }
  }

  // Status: valid at the end, the bad messages counted.
  ASSERT_GT(rx.status_count, 500);
  EXPECT_TRUE(rx.last_status.valid);
  EXPECT_EQ(rx.last_status.validity, ForceEstimatorStatus::VALID);
  EXPECT_EQ(rx.last_status.odometry_rejected, static_cast<std::uint64_t>(bad_odometry));
  EXPECT_EQ(rx.last_status.rotor_speeds_rejected, static_cast<std::uint64_t>(bad_rotor));
  EXPECT_EQ(rx.last_status.cholesky_failures, 0u);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "force_estimator_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
