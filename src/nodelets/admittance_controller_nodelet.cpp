// AdmittanceController: thin ROS wrapper of admittance::AdmittanceRunner (paper V).
// external_wrench + desired_pose | desired_trajectory + odometry -> reference (one per wrench
// sample), coupling (the MPC's), status, diagnostics; services ~engage, ~disengage, ~recalibrate,
// ~reset. The logic is in the core (the wrench step: admittance_step.h); this file publishes,
// logs, diagnoses. With ~chain_lockstep every estimator step (force_estimator_status stamped k)
// gets exactly one reference stamped k; the stale hold runs on those stamps (docs/bridge.md).
// Every completed offset calibration is kept on the parameter server (~calibration: offset,
// run_id, time), which outlives a restarted stack: a respawned nodelet offers it to the core,
// which resumes it if it is sound, of this run and the vehicle is airborne (docs/admittance.md).
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <algorithm>
#include <array>
#include <boost/make_shared.hpp>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

#include "admittance_status_message.h"
#include "admittance_step.h"
#include "passive_force_control/ForceEstimatorStatus.h"
#include "passive_force_control/admittance/admittance_runner.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/model/quaternion_utils.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/nodelet_support/odometry_conversion.h"
#include "passive_force_control/nodelet_support/parameter_writer.h"
#include "passive_force_control/nodelet_support/shared_callback_queue.h"
#include "passive_force_control/nodelet_support/trajectory_conversion.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;  // s between repeats of one kind of log line
// The watchdog wakes this long after the stale deadline: tick() needs an age beyond the timeout.
constexpr double kDeadlineMargin = 1e-3;  // s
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
    world_frame_ = support::resolveWorldFrame(pnh);
    diagnostics_ =
        support::makeDiagnostics(nh, pnh, getName(), this, &AdmittanceControllerNodelet::diagnose,
                                 &mutex_, mav_, "admittance controller " + mav_);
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
      pnh.getParam("resume_calibration", parameters.resume_calibration);
      parameters.validate();
    } catch (const ParameterError& e) {
      const std::string why = std::string(e.what()) + " (in " + source + ")";
      NODELET_ERROR("AdmittanceController %s: configuration refused: %s", mav_.c_str(),
                    why.c_str());
      return diagnostics_->refuse(why);
    }
    runner_ = std::make_unique<admittance::AdmittanceRunner>(parameters);
    step_ = std::make_unique<AdmittanceStep>(runner_.get(), world_frame_, chain_lockstep_);
    offerStoredCalibration(pnh);

    reference_pub_ = nh.advertise<geometry_msgs::PoseStamped>("reference", 10);
    status_pub_ = nh.advertise<AdmittanceStatus>("status", 10);
    coupling_pub_ = nh.advertise<AdmittanceCoupling>("coupling", 10);
    const auto hints = ros::TransportHints().tcpNoDelay();
    using Self = AdmittanceControllerNodelet;
    // Inputs and watchdog on the chain's shared queue if the launch names one.
    ros::NodeHandle chain = support::chainNodeHandle(nh, &chain_queue_);
    subs_.push_back(chain.subscribe("external_wrench", 10, &Self::onWrench, this, hints));
    subs_.push_back(chain.subscribe("desired_pose", 10, &Self::onDesiredPose, this, hints));
    subs_.push_back(
        chain.subscribe("desired_trajectory", 2, &Self::onDesiredTrajectory, this, hints));
    subs_.push_back(chain.subscribe("odometry", 10, &Self::onOdometry, this, hints));
    if (chain_lockstep_) {
      subs_.push_back(
          chain.subscribe("force_estimator_status", 10, &Self::onEstimatorStep, this, hints));
    }
    for (const admittance::AdmittanceCommand c : admittance::kAdmittanceCommands) {
      services_.push_back(pnh.advertiseService<Trigger::Request, Trigger::Response>(
          admittance::toString(c),
          [this, c](Trigger::Request&, Trigger::Response& res) { return onCommand(c, res); }));
    }
    // In lockstep the estimator's steps drive the hold (onEstimatorStep): no watchdog.
    if (!chain_lockstep_) {
      control_period_ = parameters.controlPeriod();
      watchdog_delay_ = control_period_;
      watchdog_ = chain.createTimer(ros::Duration(control_period_), &Self::onWatchdog, this);
    }
    NODELET_DEBUG("AdmittanceController %s: %s, %s%s%s", mav_.c_str(), source.c_str(),
                  parameters.summary().c_str(),
                  chain_lockstep_ ? "; chain lockstep: one reference per estimator step" : "",
                  wait_for_desired_ ? " (none before the first desired pose/trajectory)" : "");
  }

  void onWrench(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!inWorld(msg->header.frame_id, "external_wrench", Input::kWrench)) return;
    auto ref = boost::make_shared<geometry_msgs::PoseStamped>();  // fresh: zero-copy
    const AdmittanceWrenchStep out =
        step_->onWrench(*msg, chain_lockstep_ ? 0.0 : ros::Time::now().toSec(), ref.get());
    log(out.outcome.log);
    keepCalibration(out.outcome, msg->header.stamp);
    if (out.reference) publish(ref);
    if (out.reference) answered_ = msg->header.stamp;
  }

  // The predecessor's calibration (a restarted stack: the parameter server outlived it), read
  // as untrusted values: a non-number becomes NaN, a missing key an empty or NaN field, and
  // the core refuses them.
  void offerStoredCalibration(ros::NodeHandle& pnh) {
    ros::param::get("/run_id", run_id_);
    XmlRpc::XmlRpcValue entry;
    admittance::AdmittanceStoredCalibration stored;
    calibration_stored_ = pnh.getParam(kCalibrationParam, entry);
    if (calibration_stored_ && entry.getType() == XmlRpc::XmlRpcValue::TypeStruct) {
      if (entry.hasMember("offset") &&
          entry["offset"].getType() == XmlRpc::XmlRpcValue::TypeArray) {
        for (int i = 0; i < entry["offset"].size(); ++i) {
          stored.offset.push_back(number(entry["offset"][i]));
        }
      }
      if (entry.hasMember("run_id") &&
          entry["run_id"].getType() == XmlRpc::XmlRpcValue::TypeString) {
        stored.run_id = static_cast<std::string>(entry["run_id"]);
      }
      stored.time = entry.hasMember("time") ? number(entry["time"]) : std::nan("");
    }
    log(runner_->resume(calibration_stored_ ? &stored : nullptr, run_id_).log);
  }

  static double number(XmlRpc::XmlRpcValue& v) {
    if (v.getType() == XmlRpc::XmlRpcValue::TypeDouble) return static_cast<double>(v);
    if (v.getType() == XmlRpc::XmlRpcValue::TypeInt) return static_cast<int>(v);
    return std::nan("");
  }

  // The calibration in use is on the parameter server: stored when one completes, removed when
  // the FSM stops using it (landed, collision; ~disengage and ~recalibrate in onCommand), so a
  // restart resumes only what was in use. One XML-RPC call per such event (not per step), made
  // by parameter_writer_'s thread.
  void keepCalibration(const admittance::AdmittanceWrenchOutcome& o, const ros::Time& stamp) {
    for (int i = 0; i < o.transition_count; ++i) {
      const admittance::AdmittanceTransition t = o.transitions[i];
      if (t == admittance::AdmittanceTransition::kEngaged) {
        storeCalibration(stamp);
      } else if (t == admittance::AdmittanceTransition::kLanded ||
                 t == admittance::AdmittanceTransition::kCollision) {
        forgetCalibration(admittance::toString(t));
      }
    }
  }

  void storeCalibration(const ros::Time& stamp) {
    const Eigen::Vector4d& b = runner_->controller().fsm().bias();
    XmlRpc::XmlRpcValue entry, offset;
    offset.setSize(admittance::kAdmittanceAxisCount);
    for (int i = 0; i < admittance::kAdmittanceAxisCount; ++i) offset[i] = b[i];
    entry["offset"] = offset;
    entry["run_id"] = run_id_;
    entry["time"] = stamp.toSec();
    // One call (never half written), on the writer's thread: not a blocking XML-RPC call to
    // the master inside the chain's callback.
    parameter_writer_.set(getPrivateNodeHandle().resolveName(kCalibrationParam), entry);
    calibration_stored_ = true;
    NODELET_INFO("AdmittanceController %s: calibration of t = %.2f s stored in ~%s (run %s)",
                 mav_.c_str(), stamp.toSec(), kCalibrationParam, run_id_.c_str());
  }

  void forgetCalibration(const char* why) {
    if (!calibration_stored_) return;
    parameter_writer_.erase(getPrivateNodeHandle().resolveName(kCalibrationParam));
    calibration_stored_ = false;
    NODELET_INFO("AdmittanceController %s: stored calibration removed from ~%s (%s)", mav_.c_str(),
                 kCalibrationParam, why);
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
    const std::string why = support::trajectoryFromMsg(*msg, ros::Time::now().toSec(),
                                                       kOdometryQuaternionTolerance, &samples_);
    if (!why.empty()) return reject(Input::kDesired, "desired_trajectory " + why);
    std::vector<admittance::AdmittanceDesiredTrajectory::Point> points(samples_.size());
    for (std::size_t i = 0; i < samples_.size(); ++i) {
      points[i].time = samples_[i].time;
      points[i].pose = {samples_[i].position, samples_[i].yaw};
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

  // A deadline, not a poll: while the wrench stream is live the watchdog sleeps until the stream
  // would turn stale (re-armed here, never per wrench), so it wakes about once per stale_timeout
  // instead of every control period; waiting for the first wrench or stale, it ticks every
  // control period (the held reference at the control rate), keeping its phase.
  void onWatchdog(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    const admittance::AdmittanceTickOutcome out = runner_->tick(now.toSec());
    log(out.log);
    if (out.publish) publish(now, out.reference);
    const std::optional<double> deadline = runner_->staleDeadline();
    if (!deadline && watchdog_delay_ == control_period_) return;  // periodic already
    watchdog_delay_ =
        deadline ? std::max(*deadline - now.toSec(), 0.0) + kDeadlineMargin : control_period_;
    watchdog_.setPeriod(ros::Duration(watchdog_delay_));  // reset: next expiry now + delay
  }

  void publish(const ros::Time& stamp, const admittance::AdmittancePose& reference) {
    auto ref = boost::make_shared<geometry_msgs::PoseStamped>();
    step_->fillReference(stamp, reference, ref.get());
    publish(ref);
  }

  void publish(const boost::shared_ptr<geometry_msgs::PoseStamped>& ref) {
    reference_pub_.publish(geometry_msgs::PoseStamped::ConstPtr(ref));
    // The status is for an operator or a test; unheard it is not built (~commands still send it).
    if (status_pub_.getNumSubscribers() > 0) publishStatus(ref->header.stamp);
    if (coupling_pub_.getNumSubscribers() == 0) return;
    auto coupling = boost::make_shared<AdmittanceCoupling>();
    coupling->header = ref->header;
    fillAdmittanceCoupling(*runner_, coupling.get());
    coupling_pub_.publish(AdmittanceCoupling::ConstPtr(coupling));
  }

  void publishStatus(const ros::Time& stamp) {
    auto s = boost::make_shared<AdmittanceStatus>();
    s->header.stamp = stamp;
    s->header.frame_id = world_frame_;
    fillAdmittanceStatus(*runner_, s.get());
    status_pub_.publish(AdmittanceStatus::ConstPtr(s));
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
    if (r.success && (command == admittance::AdmittanceCommand::kDisengage ||
                      command == admittance::AdmittanceCommand::kRecalibrate)) {
      forgetCalibration(admittance::toString(command));
    }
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
  std::shared_ptr<support::SharedCallbackQueue> chain_queue_;  // outlives subscribers and timer
  std::unique_ptr<admittance::AdmittanceRunner> runner_;
  std::unique_ptr<AdmittanceStep> step_;  // the chain's per-message work (conversion + core)
  bool chain_lockstep_ = false;
  bool wait_for_desired_ = false;  // chain: no reference before the first desired pose/trajectory
  static constexpr const char* kCalibrationParam = "calibration";  // private: ~calibration
  std::string run_id_;               // the master's /run_id (empty without one)
  bool calibration_stored_ = false;  // ~calibration exists (stored here or by a predecessor)
  std::vector<support::TrajectorySample> samples_;  // conversion buffer, reused
  ros::Time pending_;                               // stamp of the newest estimator step
  ros::Time answered_;  // stamp of the newest reference published for a step
  std::string world_frame_, mav_;
  std::array<double, static_cast<int>(admittance::AdmittanceLogKind::kCount)> last_logged_{};
  ros::Publisher reference_pub_, status_pub_, coupling_pub_;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::ServiceServer> services_;
  ros::Timer watchdog_;          // stale-wrench deadline / control-period tick (onWatchdog)
  double control_period_ = 0.0;  // s
  double watchdog_delay_ = 0.0;  // s, the watchdog's current period
  std::unique_ptr<support::ComponentDiagnostics> diagnostics_;
  support::ParameterWriter parameter_writer_;  // last: destroyed first, its queue drained
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::AdmittanceControllerNodelet, nodelet::Nodelet)
