// AdmittanceController: thin ROS wrapper of admittance::AdmittanceRunner (paper V).
// external_wrench + desired_pose | desired_trajectory + odometry -> reference (one per wrench
// sample), status, virtual_spring_marker, diagnostics; services ~engage, ~disengage,
// ~recalibrate, ~reset. The logic is in the core; this file converts, publishes, logs, diagnoses.
// With ~chain_lockstep every step the estimator reports (force_estimator_status stamped k) gets
// exactly one reference stamped k, and the stale hold runs on those stamps, not on a timer
// (docs/bridge.md "Protocol").
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <tf2_eigen/tf2_eigen.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/Marker.h>

#include <array>
#include <boost/make_shared.hpp>
#include <memory>
#include <mutex>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

#include "passive_force_control/AdmittanceStatus.h"
#include "passive_force_control/ForceEstimatorStatus.h"
#include "passive_force_control/admittance/admittance_runner.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/nodelet_support/odometry_conversion.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;  // s between repeats of one kind of log line
// Marker colour (r, g, b) by FSM state: idle grey, calibrating yellow, engaged green, collision red
constexpr float kStateColours[4][3] = {
    {0.6F, 0.6F, 0.6F}, {0.9F, 0.8F, 0.0F}, {0.0F, 0.8F, 0.0F}, {1.0F, 0.0F, 0.0F}};
static_assert(static_cast<int>(admittance::AdmittanceLogSeverity::kWarning) ==
                  diagnostic_msgs::DiagnosticStatus::WARN,
              "the core's severities are the diagnostics levels");
namespace support = nodelet_support;
using support::kOdometryQuaternionTolerance;  // the stack's one quaternion tolerance
}  // namespace

class AdmittanceControllerNodelet : public nodelet::Nodelet {
 private:
  using Trigger = std_srvs::Trigger;
  using Input = admittance::AdmittanceInput;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::lock_guard<std::mutex> lock(mutex_);  // the diagnostics timer may fire before the end
    last_logged_.fill(-1e9);
    mav_ = support::resolveMavName(nh, pnh);
    marker_ns_ = mav_ + "/virtual_spring";
    world_frame_ = support::resolveWorldFrame(pnh);
    diagnostics_ = std::make_unique<support::ComponentDiagnostics>(
        nh, pnh, getName(), mav_, "admittance controller " + mav_,
        [this](diagnostic_updater::DiagnosticStatusWrapper& s) { diagnose(s); }, &mutex_);
    admittance::AdmittanceParameters parameters;
    std::string source = "~config_files";
    try {
      const LayeredConfig config = support::loadComponentConfig(pnh);
      source = config.describe();
      parameters = admittance::AdmittanceParameters::fromYaml(config.reader());
      // Single private parameters may override the YAML (then all is validated again).
      pnh.getParam("auto_engage", parameters.calibration.auto_engage);
      pnh.getParam("stale_timeout", parameters.stale_timeout);
      pnh.getParam("chain_lockstep", chain_lockstep_);
      pnh.getParam("wait_for_desired", wait_for_desired_);
      parameters.validate();
    } catch (const ParameterError& e) {
      const std::string why = std::string(e.what()) + " (in " + source + ")";
      NODELET_ERROR("AdmittanceController %s: configuration refused: %s", mav_.c_str(),
                    why.c_str());
      return diagnostics_->refuse(why);
    }
    runner_ = std::make_unique<admittance::AdmittanceRunner>(parameters);

    reference_pub_ = nh.advertise<geometry_msgs::PoseStamped>("reference", 10);
    status_pub_ = nh.advertise<AdmittanceStatus>("status", 10);
    marker_pub_ = nh.advertise<visualization_msgs::Marker>("virtual_spring_marker", 2);
    const auto hints = ros::TransportHints().tcpNoDelay();
    using Self = AdmittanceControllerNodelet;
    subs_.push_back(nh.subscribe("external_wrench", 10, &Self::onWrench, this, hints));
    subs_.push_back(nh.subscribe("desired_pose", 10, &Self::onDesiredPose, this, hints));
    subs_.push_back(nh.subscribe("desired_trajectory", 2, &Self::onDesiredTrajectory, this, hints));
    subs_.push_back(nh.subscribe("odometry", 10, &Self::onOdometry, this, hints));
    if (chain_lockstep_) {
      subs_.push_back(
          nh.subscribe("force_estimator_status", 10, &Self::onEstimatorStep, this, hints));
    }
    for (const admittance::AdmittanceCommand c : admittance::kAdmittanceCommands) {
      services_.push_back(pnh.advertiseService<Trigger::Request, Trigger::Response>(
          admittance::toString(c),
          [this, c](Trigger::Request&, Trigger::Response& res) { return onCommand(c, res); }));
    }
    watchdog_ = nh.createTimer(ros::Duration(parameters.controlPeriod()), &Self::onWatchdog, this);
    NODELET_INFO("AdmittanceController %s: %s, %s%s%s", mav_.c_str(), source.c_str(),
                 parameters.summary().c_str(),
                 chain_lockstep_ ? "; chain lockstep: one reference per estimator step" : "",
                 wait_for_desired_ ? " (none before the first desired pose/trajectory)" : "");
  }

  void onWrench(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!inWorld(msg->header.frame_id, "external_wrench", Input::kWrench)) return;
    const auto& f = msg->wrench.force;
    // In the chain the arrival time is the stamp: the hold must not depend on the load.
    const double stamp = msg->header.stamp.toSec();
    const admittance::AdmittanceWrenchOutcome out =
        runner_->addWrench(stamp, Eigen::Vector4d(f.x, f.y, f.z, msg->wrench.torque.z),
                           chain_lockstep_ ? stamp : ros::Time::now().toSec());
    log(out.log);
    if (out.result == admittance::AdmittanceWrenchResult::kStepped) {
      publish(msg->header.stamp, out.reference);
      answered_ = msg->header.stamp;
    }
  }

  // One estimator step (status stamped k, published after its wrench if there was one): the
  // step gets its one reference if the wrench did not give it (estimate not valid, no wrench).
  void onEstimatorStep(const ForceEstimatorStatus::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time& stamp = msg->header.stamp;
    if (stamp.isZero() || (!pending_.isZero() && stamp <= pending_)) return;  // re-sent step
    pending_ = stamp;
    const admittance::AdmittanceTickOutcome out = runner_->tick(stamp.toSec());
    log(out.log);
    if (out.marker_due && marker_pub_.getNumSubscribers() > 0) publishMarker(stamp);
    answerPending();
  }

  // Answers the newest estimator step if it has no reference yet (e.g. the desired pose came
  // after it: the world waits at its first step until the scenario has sent it).
  void answerPending() {
    if (!chain_lockstep_ || pending_.isZero() || answered_ == pending_) return;
    admittance::AdmittancePose reference;
    if (!runner_->heldReference(pending_.toSec(), &reference)) return;
    publish(pending_, reference);
    answered_ = pending_;
  }

  void onDesiredPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    admittance::AdmittancePose pose;
    if (!support::positionYawFromMsg(msg->pose.position, msg->pose.orientation,
                                     kOdometryQuaternionTolerance, &pose.position, &pose.yaw)) {
      return reject(Input::kDesired, "desired_pose is not finite or its quaternion is not unit");
    }
    if (!inWorld(msg->header.frame_id, "desired_pose", Input::kDesired)) return;
    log(runner_->setDesiredPose(pose));
    answerPending();
  }

  void onDesiredTrajectory(const trajectory_msgs::MultiDOFJointTrajectory::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string& frame = msg->header.frame_id;  // empty: the world frame
    if (!frame.empty() && !inWorld(frame, "desired_trajectory", Input::kDesired)) return;
    const double start =
        msg->header.stamp.isZero() ? ros::Time::now().toSec() : msg->header.stamp.toSec();
    std::vector<admittance::AdmittanceDesiredTrajectory::Point> points(msg->points.size());
    for (std::size_t i = 0; i < msg->points.size(); ++i) {
      const auto& p = msg->points[i];
      const bool one = p.transforms.size() == 1;
      auto& pose = points[i].pose;
      if (!one ||
          !support::positionYawFromMsg(p.transforms[0].translation, p.transforms[0].rotation,
                                       kOdometryQuaternionTolerance, &pose.position, &pose.yaw)) {
        return reject(Input::kDesired,
                      "desired_trajectory point " + std::to_string(i) +
                          (one ? " is not finite or its quaternion is not unit"
                               : " has not exactly one transform (one joint expected)"));
      }
      points[i].time = start + p.time_from_start.toSec();
    }
    log(runner_->setDesiredTrajectory(std::move(points)));
    answerPending();
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    support::OdometryState s;
    const support::OdometryProblem problem =
        support::odometryFromMsg(*msg, world_frame_, kOdometryQuaternionTolerance, &s);
    if (problem != support::OdometryProblem::kNone) {
      const std::string why = support::toString(problem);
      return reject(Input::kOdometry,
                    "odometry " + why + " (frame '" + msg->header.frame_id + "')");
    }
    log(runner_->setOdometry(s.stamp, s.position, s.velocity_world));
    // Waiting for the scenario's input: no start-pose hold, so step 0 stays unanswered.
    if (!wait_for_desired_) {
      runner_->holdStartPose({s.position, model::yawFromQuaternion(s.orientation)});
    }
  }

  void onWatchdog(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (chain_lockstep_) return;  // the estimator's steps drive the hold (onEstimatorStep)
    const ros::Time now = ros::Time::now();
    const admittance::AdmittanceTickOutcome out = runner_->tick(now.toSec());
    log(out.log);
    if (out.publish) publish(now, out.reference);
    if (out.marker_due && marker_pub_.getNumSubscribers() > 0) publishMarker(now);
  }

  void publish(const ros::Time& stamp, const admittance::AdmittancePose& reference) {
    auto ref = boost::make_shared<geometry_msgs::PoseStamped>();
    ref->header.stamp = stamp;
    ref->header.frame_id = world_frame_;
    ref->pose.position = tf2::toMsg(reference.position);
    ref->pose.orientation = tf2::toMsg(model::quaternionFromRollPitchYaw(0.0, 0.0, reference.yaw));
    reference_pub_.publish(geometry_msgs::PoseStamped::ConstPtr(ref));
    // The status is for an operator or a test; unheard it is not built (~commands still send it).
    if (status_pub_.getNumSubscribers() > 0) publishStatus(stamp);
  }

  void publishStatus(const ros::Time& stamp) {
    const admittance::AdmittanceController& c = runner_->controller();
    const admittance::AdmittanceOutput& out = c.output();
    const admittance::AdmittanceFsm& fsm = c.fsm();
    const admittance::AdmittanceCounters& n = runner_->counters();
    auto s = boost::make_shared<AdmittanceStatus>();
    s->header.stamp = stamp;
    s->header.frame_id = world_frame_;
    s->state = static_cast<std::uint8_t>(fsm.state());
    s->state_name = admittance::toString(fsm.state());
    s->last_transition = admittance::toString(fsm.lastTransition());
    s->stale_wrench = runner_->stale();
    for (int i = 0; i < admittance::kAdmittanceAxisCount; ++i) {
      s->axis_enabled[i] = c.parameters().axes[i].enabled;
      s->axis_active[i] = out.axis_active[i] && !runner_->stale();
      s->axis_limited[i] = out.axis_limited[i];
      s->offset[i] = c.axis(i).offset();
      s->offset_rate[i] = c.axis(i).rate();
      s->wrench_offset[i] = fsm.bias()[i];
      s->wrench[i] = out.corrected_wrench[i];
      s->admitted_wrench[i] = out.admitted_wrench[i];
    }
    s->landing_progress = fsm.landingProgress();
    s->calibration_progress = fsm.calibrationProgress();
    s->safe_position = tf2::toMsg(c.safeReference().position);
    s->rejected_wrench = n.rejected_wrench;
    s->rejected_desired = n.rejected_desired;
    s->rejected_odometry = n.rejected_odometry;
    s->stale_events = n.stale_events;
    status_pub_.publish(AdmittanceStatus::ConstPtr(s));
  }

  // The virtual spring of eq. 25, coloured by the FSM state.
  void publishMarker(const ros::Time& stamp) {
    admittance::AdmittanceSpringPolyline spring;
    if (!runner_->springAt(stamp.toSec(), &spring)) return;
    auto m = boost::make_shared<visualization_msgs::Marker>();
    m->header.stamp = stamp;
    m->header.frame_id = world_frame_;
    m->ns = marker_ns_;
    m->type = visualization_msgs::Marker::LINE_STRIP;
    m->action = visualization_msgs::Marker::ADD;
    m->pose.orientation.w = 1.0;
    m->scale.x = 0.01;
    m->color.a = 1.0;
    const auto& rgb = kStateColours[static_cast<int>(runner_->controller().fsm().state())];
    m->color.r = rgb[0];
    m->color.g = rgb[1];
    m->color.b = rgb[2];
    for (const Eigen::Vector3d& p : spring) m->points.push_back(tf2::toMsg(p));
    marker_pub_.publish(visualization_msgs::Marker::ConstPtr(m));
  }

  // The core's log lines; the repeating kinds at most once per kThrottle each.
  void log(const admittance::AdmittanceLogLine& line) {
    const double now = ros::Time::now().toSec();
    double& last = last_logged_[static_cast<int>(line.kind)];
    if (line.repeats && now >= last && now - last < kThrottle) return;
    last = now;
    using Level = ros::console::levels::Level;
    constexpr Level kLevels[] = {Level::Info, Level::Warn, Level::Error};  // by severity
    ROS_LOG(kLevels[static_cast<int>(line.severity)],
            std::string(ROSCONSOLE_NAME_PREFIX) + "." + getName(), "AdmittanceController %s: %s",
            mav_.c_str(), line.text.data());
  }
  void log(const admittance::AdmittanceLog& lines) {
    for (int i = 0; i < lines.count; ++i) log(lines.lines[i]);
  }
  void log(const std::optional<admittance::AdmittanceLogLine>& line) {
    if (line) log(*line);
  }
  void reject(Input input, const std::string& why) {
    log(runner_->reject(input, (why + ": ignored").c_str()));
  }
  // A message in another frame than the world frame is refused (and counted).
  bool inWorld(const std::string& frame, const char* topic, Input input) {
    if (frame == world_frame_) return true;
    reject(input, std::string(topic) + " frame '" + frame + "' is not '" + world_frame_ + "'");
    return false;
  }

  bool onCommand(admittance::AdmittanceCommand command, Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    const admittance::AdmittanceCommandResult r = runner_->command(command, now.toSec());
    res.success = r.success;
    res.message = r.message;
    NODELET_INFO("AdmittanceController %s: ~%s: %s (%s)", mav_.c_str(),
                 admittance::toString(command), r.message,
                 admittance::toString(runner_->controller().fsm().state()));
    publishStatus(now);
    return true;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const char* summary = nullptr;
    const admittance::AdmittanceLogSeverity level =
        runner_->health(&summary);  // sets summary first
    stat.summary(static_cast<unsigned char>(level), summary);
    const admittance::AdmittanceFsm& fsm = runner_->controller().fsm();
    const admittance::AdmittanceCounters& n = runner_->counters();
    stat.add("state", admittance::toString(fsm.state()));
    stat.add("last transition", admittance::toString(fsm.lastTransition()));
    stat.add("rejected wrench", n.rejected_wrench);
    stat.add("rejected desired", n.rejected_desired);
    stat.add("rejected odometry", n.rejected_odometry);
    stat.add("stale events", n.stale_events);
    stat.add("clock resets", n.clock_resets);
  }

  std::mutex mutex_;
  std::unique_ptr<admittance::AdmittanceRunner> runner_;
  bool chain_lockstep_ = false;
  bool wait_for_desired_ = false;  // chain: no reference before the first desired pose/trajectory
  ros::Time pending_;   // stamp of the newest estimator step
  ros::Time answered_;  // stamp of the newest reference published for a step
  std::string world_frame_;
  std::string mav_;
  std::string marker_ns_;  // mav_ + "/virtual_spring", built once
  std::array<double, static_cast<int>(admittance::AdmittanceLogKind::kCount)> last_logged_{};

  ros::Publisher reference_pub_, status_pub_, marker_pub_;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::ServiceServer> services_;
  ros::Timer watchdog_;
  std::unique_ptr<support::ComponentDiagnostics> diagnostics_;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::AdmittanceControllerNodelet, nodelet::Nodelet)
