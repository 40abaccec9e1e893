// rostest node of test/world_bridge.test: world manager (MujocoWorld, lockstep) + one vehicle
// manager with the HardwareBridge. This node closes the loop with a test-only hover controller
// and checks (all on sim time, from message stamps): odometry and rotor speeds arrive at 100 Hz,
// frames and the body-frame twist are right, and commands round-trip: a roll step and a thrust
// step sent on command/attitude_thrust show up in the ground-truth attitude and climb rate.
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <vector>

#include "hover_test_controller.h"
#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/RotorSpeeds.h"
#include "passive_force_control/model/firefly_parameters.h"

namespace pfc = passive_force_control;
using pfc::bridge::test::HoverCommand;
using pfc::bridge::test::HoverTestController;

namespace {

// Flight plan on sim time [s].
constexpr double kRollStart = 2.0, kRollEnd = 2.6, kRollCommand = 0.15;
constexpr double kThrustStart = 4.0, kThrustEnd = 4.3, kThrustFactor = 1.3;
constexpr double kEnd = 5.5;
constexpr double kRateWindowStart = 1.0, kRateWindowEnd = 5.0;

struct Sample {
  Eigen::Vector3d position;
  Eigen::Vector3d velocity_world;
  Eigen::Quaterniond orientation;
};

double rollOf(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(2, 1), R(2, 2));
}

Sample fromOdometry(const nav_msgs::Odometry& m) {
  Sample s;
  s.position = {m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z};
  s.orientation = Eigen::Quaterniond(m.pose.pose.orientation.w, m.pose.pose.orientation.x,
                                     m.pose.pose.orientation.y, m.pose.pose.orientation.z);
  const Eigen::Vector3d v_body(m.twist.twist.linear.x, m.twist.twist.linear.y,
                               m.twist.twist.linear.z);
  s.velocity_world = s.orientation * v_body;  // nav_msgs: twist in the child (body) frame
  return s;
}

class WorldBridgeFlight {
 public:
  explicit WorldBridgeFlight(ros::NodeHandle& nh, const pfc::model::FireflyParameters& p)
      : controller_(p.totalMass(), p.gravity) {
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    command_pub_ = nh.advertise<pfc::AttitudeThrust>("/firefly1/command/attitude_thrust", 10);
    odom_sub_ =
        nh.subscribe("/firefly1/odometry", 100, &WorldBridgeFlight::onOdometry, this, hints);
    rotor_sub_ =
        nh.subscribe("/firefly1/rotor_speeds", 100, &WorldBridgeFlight::onRotorSpeeds, this, hints);
    truth_sub_ = nh.subscribe("/ground_truth/firefly1/odometry", 100, &WorldBridgeFlight::onTruth,
                              this, hints);
    wrench_sub_ = nh.subscribe("/ground_truth/firefly1/external_wrench", 100,
                               &WorldBridgeFlight::onWrench, this, hints);
    clock_sub_ = nh.subscribe("/clock", 100, &WorldBridgeFlight::onClock, this, hints);
    sensor_sub_ = nh.subscribe("/ground_truth/firefly1/force_sensor", 100,
                               &WorldBridgeFlight::onForceSensor, this, hints);
    bridge_clock_sub_ = nh.subscribe("/firefly1/bridge_clock", 1000,
                                     &WorldBridgeFlight::onBridgeClock, this, hints);
  }

  /// The spinner's threads may be inside a callback when the test ends: shut the subscriptions
  /// down first (roscpp waits for a running callback of each), and only then are the mutex and
  /// the data members destroyed. Without this a late callback locked a destroyed mutex
  /// (boost::lock_error or SIGSEGV at teardown, once in a few runs).
  ~WorldBridgeFlight() {
    for (ros::Subscriber* sub : {&odom_sub_, &rotor_sub_, &truth_sub_, &wrench_sub_, &clock_sub_,
                                 &sensor_sub_, &bridge_clock_sub_}) {
      sub->shutdown();
    }
    command_pub_.shutdown();
  }
  WorldBridgeFlight(const WorldBridgeFlight&) = delete;
  WorldBridgeFlight& operator=(const WorldBridgeFlight&) = delete;

  /// The world waits (lockstep) for the first answer: hold it back until every subscription
  /// of this test is connected, so that no early message is missed.
  bool connected() const {
    return command_pub_.getNumSubscribers() > 0 && rotor_sub_.getNumPublishers() > 0 &&
           truth_sub_.getNumPublishers() > 0 && wrench_sub_.getNumPublishers() > 0 &&
           clock_sub_.getNumPublishers() > 0 && sensor_sub_.getNumPublishers() > 0 &&
           bridge_clock_sub_.getNumPublishers() > 0;
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& m) {
    if (!connected()) {
      return;  // the world re-sends step 0 until it is answered
    }
    const double t = m->header.stamp.toSec();
    const Sample s = fromOdometry(*m);
    HoverCommand cmd;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (odometry_.empty()) {
        controller_.setTarget(s.position);
        frame_id_ = m->header.frame_id;
        child_frame_id_ = m->child_frame_id;
      }
      odometry_[t] = s;
      cmd = controller_.compute(s.position, s.velocity_world, s.orientation);
      if (t >= kRollStart && t < kRollEnd) {
        cmd.roll = kRollCommand;
        cmd.pitch = 0.0;
        cmd.thrust = controller_.hoverThrust() / std::cos(kRollCommand);
      } else if (t >= kThrustStart && t < kThrustEnd) {
        cmd.roll = cmd.pitch = 0.0;
        cmd.thrust = kThrustFactor * controller_.hoverThrust();
      }
    }
    pfc::AttitudeThrustPtr out(new pfc::AttitudeThrust);
    out->header.stamp = m->header.stamp;  // answers this odometry
    out->roll = cmd.roll;
    out->pitch = cmd.pitch;
    out->yaw_rate = cmd.yaw_rate;
    out->thrust = cmd.thrust;
    command_pub_.publish(pfc::AttitudeThrustConstPtr(out));
  }

  void onRotorSpeeds(const pfc::RotorSpeeds::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    rotor_stamps_.push_back(m->header.stamp.toSec());
    rotor_sizes_ok_ &= m->angular_velocities.size() == 6;
  }
  void onTruth(const nav_msgs::Odometry::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    truth_[m->header.stamp.toSec()] = fromOdometry(*m);
  }
  void onWrench(const geometry_msgs::WrenchStamped::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Eigen::Vector3d f(m->wrench.force.x, m->wrench.force.y, m->wrench.force.z);
    wrench_max_ = std::max(wrench_max_, f.allFinite() ? f.norm() : 1e9);
    ++wrench_count_;
  }
  void onForceSensor(const geometry_msgs::WrenchStamped::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Eigen::Vector3d f(m->wrench.force.x, m->wrench.force.y, m->wrench.force.z);
    sensor_stamps_.push_back(m->header.stamp.toSec());
    sensor_max_ = std::max(sensor_max_, f.allFinite() ? f.norm() : 1e9);
    sensor_frames_ok_ &= m->header.frame_id == "firefly1/base_link";
  }
  void onClock(const rosgraph_msgs::Clock::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    clock_latest_ = std::max(clock_latest_, m->clock.toSec());
  }

  // The bridge's ~publish_clock (on its own topic here: the world owns /clock).
  void onBridgeClock(const rosgraph_msgs::Clock::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    bridge_clock_.push_back(m->clock.toSec());
  }

  double latestOdometry() {
    std::lock_guard<std::mutex> lock(mutex_);
    return odometry_.empty() ? -1.0 : odometry_.rbegin()->first;
  }

  HoverTestController controller_;
  ros::Publisher command_pub_;
  ros::Subscriber odom_sub_, rotor_sub_, truth_sub_, wrench_sub_, clock_sub_, sensor_sub_;
  ros::Subscriber bridge_clock_sub_;
  std::vector<double> bridge_clock_;
  std::vector<double> sensor_stamps_;
  double sensor_max_ = 0.0;
  bool sensor_frames_ok_ = true;
  std::mutex mutex_;
  std::map<double, Sample> odometry_;
  std::map<double, Sample> truth_;
  std::vector<double> rotor_stamps_;
  bool rotor_sizes_ok_ = true;
  double wrench_max_ = 0.0;
  int wrench_count_ = 0;
  double clock_latest_ = -1.0;
  std::string frame_id_, child_frame_id_;
};

/// The sample at the stamp nearest to t.
const Sample& at(const std::map<double, Sample>& series, double t) {
  static const Sample kEmpty{Eigen::Vector3d::Constant(NAN), Eigen::Vector3d::Constant(NAN),
                             Eigen::Quaterniond(NAN, NAN, NAN, NAN)};
  if (series.empty()) {
    ADD_FAILURE() << "no samples";
    return kEmpty;
  }
  auto it = series.lower_bound(t - 1e-6);
  if (it == series.end()) {
    --it;
  }
  return it->second;
}

int countIn(const std::vector<double>& stamps, double t0, double t1) {
  int n = 0;
  for (double t : stamps) {
    n += (t >= t0 - 1e-6 && t < t1 - 1e-6) ? 1 : 0;
  }
  return n;
}

double maxGapIn(std::vector<double> stamps, double t0, double t1) {
  std::sort(stamps.begin(), stamps.end());
  double gap = 0.0;
  double prev = -1.0;
  for (double t : stamps) {
    if (t < t0 || t > t1) continue;
    if (prev >= 0.0) gap = std::max(gap, t - prev);
    prev = t;
  }
  return gap;
}

}  // namespace

TEST(WorldBridge, StreamsAt100HzAndCommandsRoundTrip) {
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  const auto params =
      pfc::model::FireflyParameters::fromYamlFile(pnh.param<std::string>("vehicle_config", ""));
  WorldBridgeFlight flight(nh, params);
  tf2_ros::Buffer tf_buffer;
  tf2_ros::TransformListener tf_listener(tf_buffer);

  // Wait (bounded, wall time) until the flight plan is done in sim time.
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(120.0);
  while (ros::ok() && flight.latestOdometry() < kEnd && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.05).sleep();
  }
  ASSERT_GE(flight.latestOdometry(), kEnd)
      << "the world did not reach t = " << kEnd << " s (lockstep stalled?)";
  const bool have_tf =
      tf_buffer.canTransform("world", "firefly1/base_link", ros::Time(0), ros::Duration(2.0));

  std::lock_guard<std::mutex> lock(flight.mutex_);
  ASSERT_FALSE(flight.truth_.empty()) << "no ground truth odometry";
  ROS_INFO("samples: odometry %zu, truth %zu, rotor speeds %zu, wrench %d", flight.odometry_.size(),
           flight.truth_.size(), flight.rotor_stamps_.size(), flight.wrench_count_);
  // Frames of the bridge's odometry.
  EXPECT_EQ(flight.frame_id_, "world");
  EXPECT_EQ(flight.child_frame_id_, "firefly1/base_link");
  EXPECT_TRUE(have_tf) << "no tf world -> firefly1/base_link";
  EXPECT_GE(flight.clock_latest_, kEnd - 0.1);

  // ~publish_clock: one clock per new state, strictly increasing, at each odometry's stamp (what
  // a vehicle master without the world runs on).
  ASSERT_FALSE(flight.bridge_clock_.empty()) << "the bridge published no clock";
  for (std::size_t i = 1; i < flight.bridge_clock_.size(); ++i) {
    ASSERT_GT(flight.bridge_clock_[i], flight.bridge_clock_[i - 1])
        << "clock not increasing at " << i;
  }
  int odometry_without_clock = 0;
  for (const auto& kv : flight.odometry_) {
    if (kv.first < flight.bridge_clock_.front()) continue;  // before this test had connected
    odometry_without_clock +=
        std::binary_search(flight.bridge_clock_.begin(), flight.bridge_clock_.end(), kv.first) ? 0
                                                                                               : 1;
  }
  EXPECT_EQ(odometry_without_clock, 0);
  EXPECT_GE(flight.bridge_clock_.back(), kEnd);

  // 100 Hz on sim time: every control step's odometry and rotor speeds arrive.
  std::vector<double> odom_stamps;
  for (const auto& kv : flight.odometry_) odom_stamps.push_back(kv.first);
  const int expected = static_cast<int>(std::lround((kRateWindowEnd - kRateWindowStart) * 100));
  EXPECT_NEAR(countIn(odom_stamps, kRateWindowStart, kRateWindowEnd), expected, 1);
  EXPECT_NEAR(countIn(flight.rotor_stamps_, kRateWindowStart, kRateWindowEnd), expected, 1);
  EXPECT_LT(maxGapIn(odom_stamps, kRateWindowStart, kRateWindowEnd), 0.0101);
  EXPECT_LT(maxGapIn(flight.rotor_stamps_, kRateWindowStart, kRateWindowEnd), 0.0101);
  EXPECT_TRUE(flight.rotor_sizes_ok_);
  EXPECT_GE(flight.wrench_count_, expected);
  EXPECT_LT(flight.wrench_max_, 1.0) << "slack wire, no contact: the true external force is ~0";

  // The simulated force sensor (100 Hz in this scene): one message per sample, on sim time, in
  // the body frame, reading ~0 on the slack wire (noise 0.0125 N in z).
  EXPECT_NEAR(countIn(flight.sensor_stamps_, kRateWindowStart, kRateWindowEnd), expected, 1);
  EXPECT_LT(maxGapIn(flight.sensor_stamps_, kRateWindowStart, kRateWindowEnd), 0.0101);
  std::vector<double> sorted = flight.sensor_stamps_;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_EQ(std::adjacent_find(sorted.begin(), sorted.end()), sorted.end())
      << "a sample published twice";
  EXPECT_TRUE(flight.sensor_frames_ok_) << "force sensor frame must be firefly1/base_link";
  EXPECT_LT(flight.sensor_max_, 0.5);

  // The bridge's twist is in the body frame: rotated back to the world it matches the true
  // world velocity (mocap noise ~5 mm/s), also while tilted by the roll step.
  double worst_velocity = 0.0;
  for (double t = kRollStart + 0.2; t < kRollEnd; t += 0.05) {
    worst_velocity = std::max(
        worst_velocity,
        (at(flight.odometry_, t).velocity_world - at(flight.truth_, t).velocity_world).norm());
  }
  EXPECT_LT(worst_velocity, 0.05);

  // Roll step round trip: level before, at the commanded roll within 0.5 s.
  EXPECT_LT(std::abs(rollOf(at(flight.truth_, kRollStart - 0.05).orientation)), 0.05);
  EXPECT_NEAR(rollOf(at(flight.truth_, kRollStart + 0.5).orientation), kRollCommand, 0.03);

  // Thrust step round trip: the climb rate grows by about (factor - 1) g over the step (less
  // the motor lag of 25 ms).
  const double dv = at(flight.truth_, kThrustEnd).velocity_world.z() -
                    at(flight.truth_, kThrustStart).velocity_world.z();
  const double ideal = (kThrustFactor - 1.0) * params.gravity * (kThrustEnd - kThrustStart);
  EXPECT_GT(dv, 0.7 * ideal);
  EXPECT_LT(dv, 1.1 * ideal);
  // Hovering again at the end, near the start point.
  EXPECT_LT(
      (at(flight.truth_, kEnd).position - at(flight.truth_, kRateWindowStart).position).norm(),
      0.5);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_world_bridge");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  spinner.stop();
  return result;
}
