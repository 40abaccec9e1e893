// HardwareBridge: one vehicle's LCM hardware link (bridge::LcmVehicleLink) on ROS: <mav>/state ->
// odometry, <mav>/rotor_speeds -> rotor_speeds, command/attitude_thrust -> <mav>/command (with
// the latest state's step). LCM runs in its own thread, polled briefly to notice stale streams.
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/TimeReference.h>
#include <pluginlib/class_list_macros.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/RotorSpeeds.h"
#include "passive_force_control/bridge/lcm_vehicle_link.h"
#include "passive_force_control/bridge/world_condition.h"
#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/nodelet_support/odometry_conversion.h"
#include "passive_force_control/nodelet_support/worker_thread.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;       // s between repeats of one kind of log line
constexpr double kPollTimeout = 0.005;  // s, bounds the reaction to stale streams and shutdown
constexpr std::size_t kLinkProblemKinds =
    static_cast<std::size_t>(bridge::LinkProblem::kCommandWithoutState) + 1;
}  // namespace

class HardwareBridgeNodelet : public nodelet::Nodelet, public bridge::VehicleLinkListener {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    mav_ = nodelet_support::resolveMavName(nh, pnh);
    world_frame_ = nodelet_support::resolveWorldFrame(pnh);
    diagnostics_ =
        nodelet_support::makeDiagnostics(nh, pnh, getName(), this, &HardwareBridgeNodelet::diagnose,
                                         &mutex_, mav_, "LCM hardware link " + mav_);
    std::unique_lock<std::mutex> lock(mutex_);  // the timer's task runs once link_ exists
    try {
      readParameters(pnh);
      link_ = std::make_unique<bridge::LcmVehicleLink>(link_config_, this);
    } catch (const std::exception& e) {
      NODELET_ERROR("HardwareBridge %s: %s; the bridge does not start", mav_.c_str(), e.what());
      diagnostics_->refuse(e.what());
      return;
    }
    lock.unlock();
    frame_child_ = mav_ + "/base_link";
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odometry", 10);
    receipt_pub_ = nh.advertise<sensor_msgs::TimeReference>("odometry_receipt", 10);
    rotor_pub_ = nh.advertise<RotorSpeeds>("rotor_speeds", 10);
    command_sub_ = nh.subscribe("command/attitude_thrust", 10, &HardwareBridgeNodelet::onCommand,
                                this, ros::TransportHints().tcpNoDelay());
    lcm_thread_.start([this] { lcmLoop(); });
    NODELET_DEBUG("HardwareBridge %s: LCM %s, channels %s, %s <- %s, stale after %.3f s (%s time)",
                  mav_.c_str(), link_config_.url.c_str(), bridge::stateChannel(mav_).c_str(),
                  bridge::rotorSpeedsChannel(mav_).c_str(), bridge::commandChannel(mav_).c_str(),
                  stale_timeout_, ros::Time::isSimTime() ? "sim" : "wall");
  }

  void readParameters(ros::NodeHandle& pnh) {
    model::FireflyParameters vehicle;
    if (pnh.hasParam("vehicle_config")) {  // base file and overlays, then ~overrides
      vehicle = model::FireflyParameters::fromYaml(
          nodelet_support::loadComponentConfig(pnh, "vehicle_config").reader());
    } else {
      NODELET_WARN("HardwareBridge: no ~vehicle_config, using the built-in Firefly parameters");
    }
    link_config_.vehicle = mav_;
    link_config_.url = pnh.param<std::string>("lcm_url", bridge::kDefaultLcmUrl);
    link_config_.allow_network = pnh.param("allow_network", false);
    link_config_.limits = bridge::CommandLimits::forVehicle(vehicle, pnh.param("max_tilt", 0.6),
                                                            pnh.param("max_yaw_rate", 3.0));
    link_config_.rotor_count = model::kRotorCount;
    link_config_.max_rotor_speed_reading =
        vehicle.max_rotor_speed * pnh.param("rotor_speed_margin", 1.2);
    link_config_.quaternion_tolerance = pnh.param("quaternion_tolerance", 1e-3);
    stale_timeout_ = pnh.param("stale_timeout", 0.05);
    stale_wall_timeout_ = pnh.param("stale_wall_timeout", 1.0);
    if (!std::isfinite(stale_timeout_) || stale_timeout_ <= 0.0) {
      throw ParameterError(pnh.resolveName("stale_timeout"), "must be positive");
    }
    if (!std::isfinite(stale_wall_timeout_) || stale_wall_timeout_ < stale_timeout_) {
      throw ParameterError(pnh.resolveName("stale_wall_timeout"), "must be >= stale_timeout");
    }
    link_config_.validate();
    publish_clock_ = pnh.param("publish_clock", false);
    const std::string clock_topic = pnh.param<std::string>("clock_topic", "/clock");
    if (publish_clock_ && (!ros::Time::isSimTime() || clock_topic.empty())) {
      throw ParameterError(pnh.resolveName("publish_clock"),
                           "needs /use_sim_time: true and a ~clock_topic (it publishes sim time)");
    }
    if (publish_clock_) clock_pub_ = pnh.advertise<rosgraph_msgs::Clock>(clock_topic, 10);
  }

  // --- LCM thread ------------------------------------------------------------------------------
  void lcmLoop() {
    while (lcm_thread_.running() && ros::ok()) {
      try {
        if (link_->handle(kPollTimeout) == bridge::PollResult::kError) {
          NODELET_ERROR_THROTTLE(kThrottle, "HardwareBridge %s: LCM receive error", mav_.c_str());
          ++lcm_errors_;
          std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
        checkStale();
      } catch (const std::exception& e) {
        // Nothing a packet holds may end this thread; the packet is lost, the link goes on.
        ++lcm_errors_;
        NODELET_ERROR_THROTTLE(kThrottle, "HardwareBridge %s: %s", mav_.c_str(), e.what());
      }
    }
  }

  void onState(const pfc_lcm::vehicle_state_t& s) override {
    onStateResent(s);
    if (stale_) {
      stale_ = false;
      NODELET_INFO("HardwareBridge %s: state stream back at step %ld", mav_.c_str(),
                   static_cast<long>(s.step));
    }
    nodelet_support::OdometryState state;
    state.position = Eigen::Vector3d(s.position[0], s.position[1], s.position[2]);
    state.orientation =
        Eigen::Quaterniond(s.orientation[0], s.orientation[1], s.orientation[2], s.orientation[3]);
    // nav_msgs: twist in the child (body) frame.
    state.velocity_body = state.orientation.conjugate() *
                          Eigen::Vector3d(s.velocity[0], s.velocity[1], s.velocity[2]);
    state.angular_velocity_body =
        Eigen::Vector3d(s.angular_velocity[0], s.angular_velocity[1], s.angular_velocity[2]);
    if (publish_clock_ && s.stamp > last_clock_) {  // before the odometry stamped with it
      rosgraph_msgs::Clock clock;
      clock.clock = ros::Time(last_clock_ = s.stamp);
      clock_pub_.publish(clock);
    }
    nav_msgs::OdometryPtr odom(new nav_msgs::Odometry);
    nodelet_support::toOdometryMsg(state, ros::Time(s.stamp), world_frame_, frame_child_,
                                   odom.get());
    odom_pub_.publish(nav_msgs::OdometryConstPtr(odom));
    ++odometry_published_;
    if (receipt_pub_.getNumSubscribers() > 0) publishReceipt(s);
  }

  /// When the odometry of stamp t reached the vehicle (the world time of its state packet):
  /// what a judge needs to compare an estimate with a sensor at the time it was published.
  void publishReceipt(const pfc_lcm::vehicle_state_t& s) {
    sensor_msgs::TimeReferencePtr receipt(new sensor_msgs::TimeReference);
    receipt->header.stamp = ros::Time(std::max(0.0, s.stamp));
    receipt->time_ref = ros::Time(std::max(0.0, s.sent_time));
    receipt->source = "world step";
    receipt_pub_.publish(sensor_msgs::TimeReferenceConstPtr(receipt));
  }

  /// A re-sent state is not passed on, but the stream is alive.
  void onStateResent(const pfc_lcm::vehicle_state_t& s) override {
    last_state_ros_ = ros::Time::now();
    last_state_sent_ = s.sent_time;
    last_state_wall_ = ros::WallTime::now();
  }

  void onRotorSpeeds(const pfc_lcm::rotor_speeds_t& r) override {
    RotorSpeedsPtr msg(new RotorSpeeds);
    msg->header.stamp = ros::Time(r.stamp);
    msg->header.frame_id = frame_child_;
    msg->angular_velocities.assign(r.speeds.begin(), r.speeds.end());
    rotor_pub_.publish(RotorSpeedsConstPtr(msg));
    ++rotor_speeds_published_;
  }

  void onWorldStatus(const pfc_lcm::world_status_t& status) override {
    world_state_ = status.state;
    switch (bridge::worldCondition(status.state)) {
      case bridge::WorldCondition::kRunning:
        break;
      case bridge::WorldCondition::kPlannedRestart:
        // world_restart: planned, a restored world continues from this step (docs/faults.md).
        NODELET_WARN_THROTTLE(kThrottle,
                              "HardwareBridge %s: the world stopped at step %ld for a planned "
                              "restart: %s",
                              mav_.c_str(), static_cast<long>(status.step), status.detail.c_str());
        break;
      case bridge::WorldCondition::kShutDown:
        NODELET_WARN_THROTTLE(kThrottle, "HardwareBridge %s: the world shut down at step %ld: %s",
                              mav_.c_str(), static_cast<long>(status.step), status.detail.c_str());
        break;
      case bridge::WorldCondition::kStopped:
        NODELET_ERROR_THROTTLE(kThrottle, "HardwareBridge %s: the world stopped at step %ld: %s",
                               mav_.c_str(), static_cast<long>(status.step), status.detail.c_str());
        break;
    }
  }

  void onLinkProblem(bridge::LinkProblem problem, const std::string& what) override {
    // Each kind throttled on its own, whichever thread (LCM or ROS callback) reports it.
    std::atomic<double>& next = next_problem_log_.at(static_cast<std::size_t>(problem));
    const double now = ros::WallTime::now().toSec();
    double due = next.load();
    if (now < due || !next.compare_exchange_strong(due, now + kThrottle)) {
      return;
    }
    if (problem == bridge::LinkProblem::kCommandRejected) {
      NODELET_ERROR("HardwareBridge %s: %s: %s", mav_.c_str(), bridge::toString(problem),
                    what.c_str());
    } else {
      NODELET_WARN("HardwareBridge %s: %s: %s", mav_.c_str(), bridge::toString(problem),
                   what.c_str());
    }
  }

  /// No state for stale_timeout of ROS time (sim time in simulation, wall time on hardware),
  /// or for stale_wall_timeout of wall time (a world that stopped publishing /clock too).
  /// On sim time the age is measured from the state's own send time (world time): /clock
  /// arrives over TCP and may lag or burst relative to LCM, a receipt time would not be fair.
  void checkStale() {
    if (!link_->hasState() || stale_) {
      return;
    }
    const ros::Time now = ros::Time::now();
    const double ros_age =
        ros::Time::isSimTime() ? now.toSec() - last_state_sent_ : (now - last_state_ros_).toSec();
    const double wall_age = (ros::WallTime::now() - last_state_wall_).toSec();
    const bool stale_ros = ros_age > stale_timeout_;
    const bool stale_wall =
        wall_age > stale_wall_timeout_ || (!ros::Time::isSimTime() && wall_age > stale_timeout_);
    if (stale_ros || stale_wall) {
      stale_ = true;
      ++stale_events_;
      const bridge::WorldCondition world = bridge::worldCondition(world_state_);
      if (world == bridge::WorldCondition::kShutDown) {
        // The world said it ended: no state is expected any more.
        NODELET_WARN_THROTTLE(kThrottle,
                              "HardwareBridge %s: state stream ended: the world shut down "
                              "after step %ld",
                              mav_.c_str(), static_cast<long>(link_->latestStep()));
      } else if (world == bridge::WorldCondition::kPlannedRestart) {
        // No state is expected until the restored world runs.
        NODELET_WARN_THROTTLE(kThrottle,
                              "HardwareBridge %s: state stream paused for the world's planned "
                              "restart: no state for %.3f s (ROS time), %.3f s (wall) after "
                              "step %ld",
                              mav_.c_str(), ros_age, wall_age,
                              static_cast<long>(link_->latestStep()));
      } else {
        NODELET_ERROR_THROTTLE(kThrottle,
                               "HardwareBridge %s: state stream stale: no state for %.3f s (ROS "
                               "time), %.3f s (wall) after step %ld",
                               mav_.c_str(), ros_age, wall_age,
                               static_cast<long>(link_->latestStep()));
      }
    }
  }

  // --- ROS callback thread ---------------------------------------------------------------------
  void onCommand(const AttitudeThrust::ConstPtr& msg) {
    const bridge::AttitudeThrustValues values{msg->roll, msg->pitch, msg->yaw_rate, msg->thrust};
    const double stamp = msg->header.stamp.toSec();
    if (link_->hasState() && std::abs(stamp - link_->latestStateStamp()) > 1e-6) {
      // It answers an older (or unknown) state; still the best command there is.
      ++command_stamp_mismatch_;
      NODELET_WARN_THROTTLE(kThrottle,
                            "HardwareBridge %s: command stamped %.4f answers the state of %.4f "
                            "(step %ld)",
                            mav_.c_str(), stamp, link_->latestStateStamp(),
                            static_cast<long>(link_->latestStep()));
    }
    link_->sendCommand(values, stamp);
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const bridge::VehicleLinkCounters c = link_->counters();
    const uint64_t faults = c.faults();
    const bool new_faults = faults != faults_at_last_diag_;
    faults_at_last_diag_ = faults;
    const bridge::WorldCondition world = bridge::worldCondition(world_state_);
    if (!link_->hasState()) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no state received yet");
    } else if (world == bridge::WorldCondition::kPlannedRestart) {
      // Before the stale check: a planned restart pauses the state stream.
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "the world stopped for a planned restart");
    } else if (world == bridge::WorldCondition::kShutDown) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "the world shut down");
    } else if (stale_) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "state stream stale");
    } else if (world == bridge::WorldCondition::kStopped) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "the world stopped");
    } else if (new_faults) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "bad packets or commands since last report");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "streaming");
    }
    stat.add("lcm_url", link_config_.url);
    stat.add("latest_step", link_->latestStep());
    stat.add("world_state", world_state_.load());
    for (const auto& counter : bridge::namedCounters(c)) stat.add(counter.name, counter.value);
    stat.add("command_stamp_mismatch", command_stamp_mismatch_.load());
    stat.add("stale_events", stale_events_.load());
    stat.add("lcm_errors", lcm_errors_.load());
    stat.add("odometry_published", odometry_published_.load());
    stat.add("rotor_speeds_published", rotor_speeds_published_.load());
  }

  std::string mav_;
  std::string world_frame_ = "world";
  std::string frame_child_;
  bridge::VehicleLinkConfig link_config_;
  double stale_timeout_ = 0.05, stale_wall_timeout_ = 1.0;
  std::unique_ptr<bridge::LcmVehicleLink> link_;
  bool publish_clock_ = false;
  ros::Publisher odom_pub_, rotor_pub_, receipt_pub_, clock_pub_;
  ros::Subscriber command_sub_;
  std::mutex mutex_;  // held by the diagnostics timer
  std::unique_ptr<nodelet_support::ComponentDiagnostics> diagnostics_;

  // Written by the LCM thread.
  ros::Time last_state_ros_;
  double last_state_sent_ = 0.0, last_clock_ = -1.0;
  ros::WallTime last_state_wall_;
  std::atomic<bool> stale_{false};
  std::atomic<int> world_state_{pfc_lcm::world_status_t::RUNNING};
  std::atomic<uint64_t> stale_events_{0}, lcm_errors_{0}, command_stamp_mismatch_{0};
  std::atomic<uint64_t> odometry_published_{0}, rotor_speeds_published_{0};
  std::array<std::atomic<double>, kLinkProblemKinds> next_problem_log_{};  // wall s, per kind
  uint64_t faults_at_last_diag_ = 0;
  nodelet_support::WorkerThread lcm_thread_;  // last: joined before the rest goes
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::HardwareBridgeNodelet, nodelet::Nodelet)
