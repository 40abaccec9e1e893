// rostest: drives a real AdmittanceController nodelet on simulated time and checks that every
// reference it publishes is the one the core library computes for the same inputs, and that bad
// inputs are ignored, counted and reported.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/NodeletLoad.h>
#include <nodelet/NodeletUnload.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <std_srvs/Trigger.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <memory>

#include "passive_force_control/AdmittanceStatus.h"
#include "passive_force_control/admittance/admittance_controller.h"
#include "passive_force_control/admittance/admittance_desired_trajectory.h"
#include "passive_force_control/model/quaternion_utils.h"

using namespace passive_force_control;
using admittance::AdmittancePose;

namespace {

constexpr double kDt = 0.01;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

class AdmittanceNodeletTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ros::NodeHandle pnh("~");
    std::string config;
    ASSERT_TRUE(pnh.getParam("config_file", config));
    parameters_ = admittance::AdmittanceParameters::fromYamlFile(config);
    core_ = std::make_unique<admittance::AdmittanceController>(parameters_);

    clock_pub_ = nh_.advertise<rosgraph_msgs::Clock>("/clock", 10);
    wrench_pub_ = nh_.advertise<geometry_msgs::WrenchStamped>("external_wrench", 100);
    pose_pub_ = nh_.advertise<geometry_msgs::PoseStamped>("desired_pose", 10);
    trajectory_pub_ =
        nh_.advertise<trajectory_msgs::MultiDOFJointTrajectory>("desired_trajectory", 2);
    odometry_pub_ = nh_.advertise<nav_msgs::Odometry>("odometry", 10);
    reference_sub_ = nh_.subscribe("reference", 100, &AdmittanceNodeletTest::onReference, this);
    status_sub_ = nh_.subscribe("status", 100, &AdmittanceNodeletTest::onStatus, this);
    ASSERT_TRUE(waitFor([&] {
      return wrench_pub_.getNumSubscribers() > 0 && pose_pub_.getNumSubscribers() > 0 &&
             odometry_pub_.getNumSubscribers() > 0 && trajectory_pub_.getNumSubscribers() > 0 &&
             reference_sub_.getNumPublishers() > 0 && status_sub_.getNumPublishers() > 0 &&
             clock_pub_.getNumSubscribers() > 0;
    })) << "the nodelet did not come up";
    ASSERT_TRUE(ros::service::waitForService("admittance_controller/engage", 10000));
    desired_.position = Eigen::Vector3d(0.5, -1.0, 1.6);
    desired_.yaw = 0.4;
    setClock(t_);
    publishDesired(desired_);
  }

  template <typename F>
  bool waitFor(F done, double timeout = 10.0) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::ok() && ros::WallTime::now() < end) {
      ros::spinOnce();
      if (done()) return true;
      ros::WallDuration(0.001).sleep();
    }
    return false;
  }

  void onReference(const geometry_msgs::PoseStamped::ConstPtr& m) {
    references_[m->header.stamp] = m;
  }
  void onStatus(const AdmittanceStatus::ConstPtr& m) { last_status_ = m; }

  void setClock(double t) {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(t);
    clock_pub_.publish(c);
  }

  void publishDesired(const AdmittancePose& d, double qx_scale = 1.0, double x = 0.0) {
    geometry_msgs::PoseStamped p;
    p.header.stamp = ros::Time(t_);
    p.header.frame_id = "world";
    p.pose.position.x = d.position.x() + x;
    p.pose.position.y = d.position.y();
    p.pose.position.z = d.position.z();
    const Eigen::Quaterniond q = model::quaternionFromRollPitchYaw(0, 0, d.yaw);
    p.pose.orientation.w = q.w() * qx_scale;
    p.pose.orientation.z = q.z() * qx_scale;
    pose_pub_.publish(p);
    ros::WallDuration(0.3).sleep();  // another connection: let it land before the wrench
    ros::spinOnce();
  }

  geometry_msgs::WrenchStamped wrench(double t, const Eigen::Vector4d& w) const {
    geometry_msgs::WrenchStamped m;
    m.header.stamp = ros::Time(t);
    m.header.frame_id = "world";
    m.wrench.force.x = w[0];
    m.wrench.force.y = w[1];
    m.wrench.force.z = w[2];
    m.wrench.torque.z = w[3];
    return m;
  }

  // Advances the clock one period, sends the wrench stamped with it, waits for the reference.
  geometry_msgs::PoseStamped::ConstPtr stepNodelet(const Eigen::Vector4d& w) {
    t_ += kDt;
    setClock(t_);
    wrench_pub_.publish(wrench(t_, w));
    const ros::Time stamp(t_);
    if (!waitFor([&] { return references_.count(stamp) > 0; })) return nullptr;
    return references_[stamp];
  }

  // The same step in the nodelet and in the core; the references must agree.
  void stepBoth(const Eigen::Vector4d& w, const admittance::AdmittanceVehicleState& vehicle = {}) {
    const auto ref = stepNodelet(w);
    ASSERT_TRUE(ref) << "no reference for t = " << t_;
    const admittance::AdmittanceOutput& out = core_->step(w, desired_, vehicle);
    expectReference(*ref, out.reference);
  }

  void expectReference(const geometry_msgs::PoseStamped& ref, const AdmittancePose& expected) {
    EXPECT_EQ(ref.header.frame_id, "world");
    EXPECT_NEAR(ref.pose.position.x, expected.position.x(), 1e-12);
    EXPECT_NEAR(ref.pose.position.y, expected.position.y(), 1e-12);
    EXPECT_NEAR(ref.pose.position.z, expected.position.z(), 1e-12);
    const Eigen::Quaterniond q(ref.pose.orientation.w, ref.pose.orientation.x,
                               ref.pose.orientation.y, ref.pose.orientation.z);
    EXPECT_NEAR(std::abs(model::wrapAngle(model::yawFromQuaternion(q) - expected.yaw)), 0.0, 1e-9);
  }

  bool call(const std::string& name, bool expect_success = true) {
    std_srvs::Trigger srv;
    if (!ros::service::call("admittance_controller/" + name, srv)) return false;
    ros::spinOnce();
    return srv.response.success == expect_success;
  }

  bool waitForStatus(std::function<bool(const AdmittanceStatus&)> ok) {
    return waitFor([&] { return last_status_ && ok(*last_status_); }, 5.0);
  }

  ros::NodeHandle nh_;
  ros::Publisher clock_pub_, wrench_pub_, pose_pub_, trajectory_pub_, odometry_pub_;
  ros::Subscriber reference_sub_, status_sub_;
  std::map<ros::Time, geometry_msgs::PoseStamped::ConstPtr> references_;
  AdmittanceStatus::ConstPtr last_status_;
  admittance::AdmittanceParameters parameters_;
  std::unique_ptr<admittance::AdmittanceController> core_;
  AdmittancePose desired_;
  double t_ = 100.0;
};

/// Waits (at most 2 s of wall time) until ~calibration is on the parameter server or gone.
bool storedCalibrationIs(bool present) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(2.0);
  while (ros::param::has("admittance_controller/calibration") != present) {
    if (ros::WallTime::now() > deadline) return false;
    ros::WallDuration(0.01).sleep();
  }
  return true;
}

TEST_F(AdmittanceNodeletTest, ReferenceMovesAsTheCoreSaysAndBadInputIsCounted) {
  // Idle: the force is ignored, the reference is the desired pose.
  for (int i = 0; i < 20; ++i) stepBoth(Eigen::Vector4d(3.0, 0, 0, 0));
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.state == s.IDLE; }));

  // Engage through the service; calibrate on a constant 0.3 N bias.
  ASSERT_TRUE(call("engage"));
  ASSERT_TRUE(core_->engage().success);
  const Eigen::Vector4d bias(0.3, -0.3, 0.3, 0.02);
  const int calibration = static_cast<int>(std::lround(parameters_.calibration.duration / kDt));
  for (int i = 0; i < calibration; ++i) stepBoth(bias);
  ASSERT_EQ(core_->fsm().state(), admittance::AdmittanceState::kEngaged);
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.state == s.ENGAGED; }));
  EXPECT_NEAR(last_status_->wrench_offset[0], 0.3, 1e-12);
  // The completed calibration is on the parameter server, for a restarted stack (written by
  // the nodelet's parameter writer thread, off the chain's callback: allow it a moment).
  {
    XmlRpc::XmlRpcValue entry;
    ASSERT_TRUE(storedCalibrationIs(true));
    ASSERT_TRUE(ros::param::get("admittance_controller/calibration", entry));
    ASSERT_EQ(entry["offset"].size(), 4);
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR(static_cast<double>(entry["offset"][i]), bias[i], 1e-12);
    std::string run_id;
    ASSERT_TRUE(ros::param::get("/run_id", run_id));
    EXPECT_EQ(static_cast<std::string>(entry["run_id"]), run_id);
    EXPECT_NEAR(static_cast<double>(entry["time"]), t_, 1e-6);  // the completing wrench's stamp
  }

  // A pull in x and y: the reference moves exactly as the core computes.
  const Eigen::Vector4d pull = bias + Eigen::Vector4d(2.0, -1.5, 0.0, 0.3);
  for (int i = 0; i < 150; ++i) stepBoth(pull);
  ASSERT_GT(core_->output().offset[0], 0.3);  // it did move
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.axis_active[0]; }));

  // NaN, wrong frame and a stamp from the past are ignored and counted; the state is intact.
  t_ += kDt;
  setClock(t_);
  wrench_pub_.publish(wrench(t_, Eigen::Vector4d(kNaN, 0, 0, 0)));
  auto wrong_frame = wrench(t_, pull);
  wrong_frame.header.frame_id = "firefly_test/base_link";
  wrench_pub_.publish(wrong_frame);
  wrench_pub_.publish(wrench(t_ - 0.5, pull));
  t_ -= kDt;  // the next valid sample takes this period
  for (int i = 0; i < 10; ++i) stepBoth(pull);
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.rejected_wrench == 3; }))
      << (last_status_ ? last_status_->rejected_wrench : 0u);

  // A NaN desired pose and a non-unit quaternion are ignored: the old desired pose stays.
  AdmittancePose nan_pose = desired_;
  nan_pose.position.x() = kNaN;
  publishDesired(nan_pose);
  publishDesired(desired_, 1.3);
  for (int i = 0; i < 5; ++i) stepBoth(pull);
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.rejected_desired == 2; }));

  // Stale stream: no wrench for 0.3 s -> the reference freezes (hold) and the status says so.
  const auto last = references_[ros::Time(t_)];
  for (int i = 0; i < 30; ++i) {
    t_ += kDt;
    setClock(t_);
    ros::WallDuration(0.005).sleep();
    ros::spinOnce();
  }
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.stale_wrench; }));
  EXPECT_EQ(last_status_->stale_events, 1u);
  ASSERT_TRUE(waitFor([&] { return references_.rbegin()->first > ros::Time(t_ - 0.15); }));
  const auto frozen = references_.rbegin()->second;
  EXPECT_EQ(frozen->pose.position.x, last->pose.position.x);
  EXPECT_EQ(frozen->pose.position.y, last->pose.position.y);
  core_->hold();
  // Resumed: one step from rest (the hold zeroed the rates), exactly like the core.
  for (int i = 0; i < 20; ++i) stepBoth(pull);
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return !s.stale_wrench; }));

  // A desired trajectory replaces the desired pose; the offset rides on it.
  trajectory_msgs::MultiDOFJointTrajectory traj;
  traj.header.stamp = ros::Time(t_);
  traj.header.frame_id = "world";
  for (int k = 0; k < 3; ++k) {
    trajectory_msgs::MultiDOFJointTrajectoryPoint p;
    geometry_msgs::Transform tf;
    tf.translation.x = desired_.position.x() + 0.5 * k;
    tf.translation.y = desired_.position.y();
    tf.translation.z = desired_.position.z();
    tf.rotation.w = 1.0;
    p.transforms.push_back(tf);
    p.time_from_start = ros::Duration(1.0 * k);
    traj.points.push_back(p);
  }
  trajectory_pub_.publish(traj);
  ros::WallDuration(0.3).sleep();
  // The same trajectory for the core, built from the same (nanosecond-rounded) stamps.
  admittance::AdmittanceDesiredTrajectory expected;
  {
    std::vector<admittance::AdmittanceDesiredTrajectory::Point> points;
    for (const auto& p : traj.points) {
      admittance::AdmittanceDesiredTrajectory::Point q;
      q.time = traj.header.stamp.toSec() + p.time_from_start.toSec();
      q.pose.position =
          Eigen::Vector3d(p.transforms[0].translation.x, p.transforms[0].translation.y,
                          p.transforms[0].translation.z);
      q.pose.yaw = 0.0;
      points.push_back(q);
    }
    ASSERT_TRUE(expected.set(points, nullptr));
  }
  auto sampleNext = [&] { desired_ = expected.sample(ros::Time(t_ + kDt).toSec()); };
  for (int i = 0; i < 50; ++i) {
    sampleNext();
    stepBoth(pull);
  }
  EXPECT_GT(desired_.position.x(), 0.7);  // the desired pose did move along the trajectory
  // A trajectory with a NaN point is refused and counted; the previous one stays in use.
  traj.points[1].transforms[0].translation.y = kNaN;
  trajectory_pub_.publish(traj);
  ros::WallDuration(0.3).sleep();
  for (int i = 0; i < 3; ++i) {
    sampleNext();
    stepBoth(pull);
  }
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.rejected_desired == 3; }));

  // Collision: the vehicle hits something in -y; within the same step the reference goes to
  // the retreat point computed from the odometry.
  nav_msgs::Odometry odom;
  odom.header.stamp = ros::Time(t_);
  odom.header.frame_id = "world";
  odom.pose.pose.position.x = 1.0;
  odom.pose.pose.position.y = -1.9;
  odom.pose.pose.position.z = 1.6;
  odom.pose.pose.orientation.w = 1.0;
  odometry_pub_.publish(odom);
  ros::WallDuration(0.3).sleep();
  admittance::AdmittanceVehicleState vehicle;
  vehicle.valid = true;
  vehicle.position = Eigen::Vector3d(1.0, -1.9, 1.6);
  sampleNext();
  stepBoth(bias + Eigen::Vector4d(0.0, 30.0, 0.0, 0.0), vehicle);
  ASSERT_EQ(core_->fsm().state(), admittance::AdmittanceState::kCollision);
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.state == s.COLLISION; }));
  // No longer in use: a restart must not resume it (nor leave collision mode by it).
  EXPECT_TRUE(storedCalibrationIs(false));
  EXPECT_NEAR(references_[ros::Time(t_)]->pose.position.y, -1.9 + 0.8, 1e-9);
  EXPECT_TRUE(call("engage", false));  // refused in collision mode
  EXPECT_TRUE(call("reset"));
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.state == s.IDLE; }));
  EXPECT_TRUE(call("disengage"));  // already idle: fine
}

// The stack restarted: the nodelet unloaded and loaded again in its manager, the parameter
// server (and its ~calibration) kept. Airborne, it engages on the stored offset after
// T_landing without calibrating; standing on the ground it calibrates anew.
TEST_F(AdmittanceNodeletTest, RestartedNodeletResumesTheStoredCalibrationOnlyWhenAirborne) {
  std::string run_id;
  ASSERT_TRUE(ros::param::get("/run_id", run_id));
  auto restart = [&](double offset_z, bool a_string_in_it = false) {
    XmlRpc::XmlRpcValue entry, offset;
    offset.setSize(4);
    offset[0] = 0.2;
    offset[1] = 0.0;
    offset[2] = offset_z;
    offset[3] = 0.0;
    if (a_string_in_it) offset[1] = std::string("0.0");
    entry["offset"] = offset;
    entry["run_id"] = run_id;
    entry["time"] = 42.5;
    ros::param::set("admittance_controller/calibration", entry);
    nodelet::NodeletUnload unload;
    unload.request.name = ros::this_node::getNamespace() + "/admittance_controller";
    ASSERT_TRUE(ros::service::call("manager/unload_nodelet", unload));
    ASSERT_TRUE(unload.response.success);
    ASSERT_TRUE(waitFor([&] { return wrench_pub_.getNumSubscribers() == 0; }));
    nodelet::NodeletLoad load;
    load.request.name = unload.request.name;
    load.request.type = "passive_force_control/AdmittanceController";
    ASSERT_TRUE(ros::service::call("manager/load_nodelet", load));
    ASSERT_TRUE(load.response.success);
    ASSERT_TRUE(waitFor([&] {
      return wrench_pub_.getNumSubscribers() > 0 && pose_pub_.getNumSubscribers() > 0 &&
             status_sub_.getNumPublishers() > 0 && clock_pub_.getNumSubscribers() > 0;
    }));
    last_status_.reset();
    publishDesired(desired_);
  };
  const int check = static_cast<int>(std::lround(parameters_.landing.duration / kDt));

  ASSERT_NO_FATAL_FAILURE(restart(-1.35));
  // The wire carries 1.9 N more than at the calibration: with the stored offset that is a force.
  const Eigen::Vector4d loaded(0.2, 0.0, -3.25, 0.0);
  for (int i = 0; i < check - 1; ++i) ASSERT_TRUE(stepNodelet(loaded));
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.state == s.IDLE; }));
  ASSERT_TRUE(stepNodelet(loaded));
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.state == s.ENGAGED; }));
  EXPECT_EQ(last_status_->last_transition, "engaged (stored calibration resumed)");
  EXPECT_NEAR(last_status_->wrench_offset[2], -1.35, 1e-12);
  EXPECT_NEAR(last_status_->wrench_offset[0], 0.2, 1e-12);
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(stepNodelet(loaded));
  const auto ref = references_[ros::Time(t_)];
  EXPECT_LT(ref->pose.position.z, desired_.position.z() - 0.02);      // complies to the load
  EXPECT_TRUE(ros::param::has("admittance_controller/calibration"));  // still the one in use

  // An entry with a string among the numbers (the parameter server is untrusted): refused, idle.
  ASSERT_NO_FATAL_FAILURE(restart(-1.35, true));
  for (int i = 0; i < check + 10; ++i) ASSERT_TRUE(stepNodelet(loaded));
  const auto idleNow = [&](const AdmittanceStatus& s) {
    return s.header.stamp == ros::Time(t_) && s.state == s.IDLE;  // the last step's status
  };
  ASSERT_TRUE(waitForStatus(idleNow));
  EXPECT_EQ(last_status_->wrench_offset[2], 0.0);

  // Restarted again, standing on its pad (the ground carries the weight): calibrates anew.
  ASSERT_NO_FATAL_FAILURE(restart(-1.35));
  for (int i = 0; i < check + 10; ++i) ASSERT_TRUE(stepNodelet(Eigen::Vector4d(0, 0, 15.0, 0)));
  ASSERT_TRUE(waitForStatus(idleNow));
  EXPECT_EQ(last_status_->wrench_offset[2], 0.0);
  ASSERT_TRUE(call("engage"));  // and the ordinary calibration runs
  for (int i = 0; i < 60; ++i) ASSERT_TRUE(stepNodelet(Eigen::Vector4d(0, 0, -0.5, 0)));
  ASSERT_TRUE(waitForStatus([](const AdmittanceStatus& s) { return s.state == s.ENGAGED; }));
  EXPECT_EQ(last_status_->last_transition, "engaged (offset calibrated)");
  EXPECT_NEAR(last_status_->wrench_offset[2], -0.5, 1e-12);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_admittance_nodelet");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
