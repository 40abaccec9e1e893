// LinearMpc: thin ROS wrapper of mpc::LinearMpcSupervisor (odometry acceptance, failsafe,
// initial hold, reference checks) around mpc::LinearMpc. odometry + reference | reference_
// trajectory [+ external_wrench] -> command/attitude_thrust once per odometry message (stamp =
// odometry stamp), predicted_trajectory, diagnostics. Converts, publishes, logs and reports.
// With ~wait_for_reference the command for odometry k waits for the reference stamped k
// (mpc::ReferencePairing; docs/bridge.md "Protocol").
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <tf2_eigen/tf2_eigen.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <algorithm>
#include <boost/make_shared.hpp>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

#include "linear_mpc_configuration.h"
#include "linear_mpc_messages.h"
#include "linear_mpc_step.h"
#include "passive_force_control/AdmittanceCoupling.h"
#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/mpc/linear_mpc_supervisor.h"
#include "passive_force_control/mpc/reference_pairing.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/nodelet_support/odometry_conversion.h"
#include "passive_force_control/nodelet_support/shared_callback_queue.h"
#include "passive_force_control/nodelet_support/trajectory_conversion.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;  // s between repeats of one kind of log line
// The watchdog wakes this long after the odometry deadline: the silence must exceed the timeout.
constexpr double kDeadlineMargin = 1e-3;  // s
using nodelet_support::kOdometryQuaternionTolerance;
}  // namespace

class LinearMpcNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    std::lock_guard<std::mutex> lock(mutex_);  // no callback before the supervisor exists
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    world_frame_ = nodelet_support::resolveWorldFrame(pnh);
    ros::NodeHandle& nh = getNodeHandle();
    mav_ = nodelet_support::resolveMavName(nh, pnh);
    command_frame_ = mav_ + "/base_link";
    diagnostics_ = nodelet_support::makeDiagnostics(
        nh, pnh, getName(), this, &LinearMpcNodelet::diagnose, &mutex_, mav_, "linear mpc " + mav_);
    LinearMpcNodeletConfig config;
    try {
      config = loadLinearMpcNodeletConfig(pnh);
      supervisor_ = std::make_unique<mpc::LinearMpcSupervisor>(config.params, config.safety);
      pairing_ = std::make_unique<mpc::ReferencePairing>(config.pairing);
      admittance_ = config.admittance;
      step_ = std::make_unique<LinearMpcStep>(supervisor_.get(), pairing_.get(), world_frame_,
                                              command_frame_);
    } catch (const ParameterError& e) {
      NODELET_ERROR("linear MPC %s: configuration refused (%s): %s", mav_.c_str(),
                    config.source.c_str(), e.what());
      diagnostics_->refuse(e.what());
      return;
    }
    const mpc::LinearMpcParameters& params = supervisor_->parameters();
    command_pub_ = nh.advertise<AttitudeThrust>("command/attitude_thrust", 10);
    path_pub_ = nh.advertise<nav_msgs::Path>("predicted_trajectory", 2);
    // Inputs and timers on the chain's shared queue if the launch names one.
    ros::NodeHandle chain = nodelet_support::chainNodeHandle(nh, &chain_queue_);
    odometry_sub_ = chain.subscribe("odometry", 10, &LinearMpcNodelet::onOdometry, this,
                                    ros::TransportHints().tcpNoDelay());
    reference_sub_ = chain.subscribe("reference", 10, &LinearMpcNodelet::onReference, this);
    trajectory_sub_ =
        chain.subscribe("reference_trajectory", 10, &LinearMpcNodelet::onTrajectory, this);
    // The estimator's wrench and the admittance's state (in-process, zero-copy): the observer
    // source takes the admitted force as known while engaged (docs/control_design.md).
    if (params.disturbance_source != mpc::DisturbanceSource::kNone) {
      wrench_sub_ = chain.subscribe("external_wrench", 10, &LinearMpcNodelet::onWrench, this);
    }
    if (params.disturbance_source == mpc::DisturbanceSource::kObserver &&
        params.admittance_known_force) {
      admittance_sub_ = chain.subscribe("coupling", 10, &LinearMpcNodelet::onCoupling, this);
    }
    // Started by the first usable odometry (before it nothing is sent), see onWatchdog.
    failsafe_period_ = 1.0 / supervisor_->safety().failsafe_rate;
    watchdog_delay_ = failsafe_period_;
    watchdog_ = chain.createTimer(ros::Duration(failsafe_period_), &LinearMpcNodelet::onWatchdog,
                                  this, /*oneshot=*/false, /*autostart=*/false);
    if (pairing_->parameters().waits()) {
      // Wall clock: in lockstep the simulated clock stands still while a step waits.
      const double period = std::min(0.05, pairing_->parameters().reference_timeout / 5.0);
      pairing_timer_ =
          chain.createWallTimer(ros::WallDuration(period), &LinearMpcNodelet::onPairingTimer, this);
    }
    NODELET_DEBUG("linear MPC %s (%s): %d x %.2f s, %s (warm start %s), disturbance %s",
                  mav_.c_str(), config.source.c_str(), params.horizon_steps, params.prediction_dt,
                  supervisor_->mpc().solverName(), params.warm_start ? "on" : "off",
                  mpc::toString(params.disturbance_source));
    if (pairing_->parameters().waits()) {
      NODELET_DEBUG("linear MPC %s: %s", mav_.c_str(), pairing_->parameters().describe().c_str());
    }
  }

  void onReference(const geometry_msgs::PoseStampedConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const MpcReferenceStep out = step_->onReference(*msg, ros::Time::now().toSec(),
                                                    ros::WallTime::now().toSec(), nextCommand());
    if (!out.refused.empty()) {
      const geometry_msgs::Point& p = msg->pose.position;
      NODELET_WARN_THROTTLE(kThrottle, "%s: reference (%.2f, %.2f, %.2f) %s: refused, holding %s",
                            mav_.c_str(), p.x, p.y, p.z, out.refused.c_str(),
                            "the last safe reference");
    }
    publishComputed(out.command);
  }

  void onTrajectory(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto refuse = [this](const std::string& why, bool counted = false) {
      if (!counted) supervisor_->countRejectedTrajectory(why);
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: reference_trajectory refused (%s), holding the last safe "
                            "reference",
                            mav_.c_str(), why.c_str());
    };
    if (!step_->inWorld(msg->header.frame_id))
      return refuse("frame '" + msg->header.frame_id + "'");
    const std::string why = nodelet_support::trajectoryFromMsg(
        *msg, ros::Time::now().toSec(), kOdometryQuaternionTolerance, &samples_);
    if (!why.empty()) return refuse(why);
    trajectory_.clear();
    trajectory_.reserve(samples_.size());
    for (const nodelet_support::TrajectorySample& sample : samples_) {
      mpc::MpcReferencePoint r;
      r.position = sample.position;
      r.yaw = sample.yaw;
      r.velocity = sample.velocity;
      r.acceleration = sample.acceleration;
      trajectory_.append(sample.time, r);
    }
    const mpc::ReferenceCheck check = supervisor_->setTrajectory(trajectory_);
    if (check != mpc::ReferenceCheck::kAccepted) return refuse(mpc::toString(check), true);
    if (const auto held = pairing_->onTrajectory()) compute(*held);
  }

  void onWrench(const geometry_msgs::WrenchStampedConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    Eigen::Vector3d force;
    tf2::fromMsg(msg->wrench.force, force);
    if (msg->header.frame_id != world_frame_ || !force.allFinite() || msg->header.stamp.isZero()) {
      supervisor_->countRejectedWrench("external_wrench not finite, unstamped or not in world");
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: external_wrench refused (NaN/Inf, zero stamp or frame '%s' "
                            "instead of '%s'); the observer carries the offset",
                            mav_.c_str(), msg->header.frame_id.c_str(), world_frame_.c_str());
      return;
    }
    supervisor_->mpc().setMeasuredForce(force, msg->header.stamp.toSec());
  }

  void onCoupling(const AdmittanceCouplingConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const mpc::AdmittanceCoupling state = couplingFromMsg(*msg, admittance_);
    if (msg->header.stamp.isZero() || !supervisor_->mpc().setAdmittanceState(state)) {
      supervisor_->countRejectedWrench("admittance coupling not finite or unstamped");
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: admittance coupling refused (NaN/Inf offset or zero stamp); the "
                            "observer carries the whole force",
                            mav_.c_str());
    }
  }

  void onOdometry(const nav_msgs::OdometryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    const MpcOdometryStep out =
        step_->onOdometry(*msg, now.toSec(), ros::WallTime::now().toSec(), nextCommand());
    if (out.problem != nodelet_support::OdometryProblem::kNone) {
      const std::string why =
          out.problem == nodelet_support::OdometryProblem::kWrongFrame
              ? "frame '" + msg->header.frame_id + "' instead of '" + world_frame_ + "'"
              : nodelet_support::toString(out.problem);
      const mpc::SupervisorStep step = supervisor_->onUnusableOdometry(why, now.toSec());
      report(step);
      // Still one command per odometry message: the hardware link waits for it.
      publish(step.command, msg->header.stamp.isZero() ? now : msg->header.stamp);
      return;
    }
    publishComputed(out.command);
  }

  // The command for a released odometry sample (the newest one: stamped step_->heldStamp()).
  void compute(const mpc::PairedOdometry& odometry) {
    publishComputed(step_->compute(odometry, ros::Time::now().toSec(), ros::WallTime::now().toSec(),
                                   nextCommand()));
  }

  // The message the next command is filled into: a fresh one after each publish (a zero-copy
  // subscriber may still hold the published one), reused while no command was computed.
  AttitudeThrust* nextCommand() {
    if (!next_command_) next_command_ = boost::make_shared<AttitudeThrust>();
    return next_command_.get();
  }

  void publishComputed(const MpcCommandStep& c) {
    if (!c.computed) return;
    if (c.release != mpc::PairingRelease::kPaired) {
      NODELET_WARN_THROTTLE(kThrottle, "%s: odometry %.3f: %s; command from the last reference",
                            mav_.c_str(), c.stamp, mpc::toString(c.release));
    }
    report(c.step);
    if (!watchdog_started_ && supervisor_->hasOdometry()) {
      watchdog_started_ = true;
      watchdog_.start();  // the first usable odometry arms the vehicle and the watchdog
    }
    command_pub_.publish(boost::shared_ptr<const AttitudeThrust>(std::move(next_command_)));
    next_command_.reset();
    if (!c.step.failsafe && path_pub_.getNumSubscribers() > 0) publishPath(step_->heldStamp());
  }

  void onPairingTimer(const ros::WallTimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (const auto released = pairing_->poll(ros::WallTime::now().toSec())) compute(*released);
  }

  void report(const mpc::SupervisorStep& step) {
    if (step.failsafe) {
      NODELET_ERROR_THROTTLE(kThrottle, "%s: %s: not used; failsafe (level, hover, then descent)",
                             mav_.c_str(), supervisor_->counters().last_rejection.c_str());
      return;
    }
    if (step.initial_hold) {
      const Eigen::Vector3d& p = supervisor_->mpc().reference().points().front().position;
      NODELET_INFO("%s: no reference yet, holding (%.2f, %.2f, %.2f)", mav_.c_str(), p.x(), p.y(),
                   p.z());
    }
    if (step.resumed_after >= 0.0) {
      NODELET_WARN("%s: odometry back after %.2f s, MPC resumes", mav_.c_str(), step.resumed_after);
    }
    if (supervisor_->mpc().lastSolve().fallback) {
      NODELET_WARN_THROTTLE(kThrottle, "%s: QP solver failed, saturated LQR fallback (%d so far)",
                            mav_.c_str(), supervisor_->mpc().fallbackCount());
    }
  }

  void onWatchdog(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    const double wall_now = ros::WallTime::now().toSec();
    const auto command = supervisor_->onWatchdog(now.toSec(), wall_now);
    armWatchdog(now.toSec(), wall_now);
    if (!command) return;
    NODELET_ERROR_THROTTLE(kThrottle,
                           "%s: no usable odometry for %.2f s: level attitude, hover thrust for "
                           "%.1f s, then slow descent",
                           mav_.c_str(), supervisor_->silence(now.toSec()),
                           supervisor_->safety().failsafe_hover_time);
    publish(*command, now);
  }

  // A deadline, not a poll: while odometry is fresh the watchdog sleeps until it would be overdue
  // on both clocks (re-armed here, never per message), so it wakes about once per
  // odometry_timeout instead of at failsafe_rate; in the failsafe it fires at failsafe_rate,
  // keeping its phase.
  void armWatchdog(double now, double wall_now) {
    const double due = supervisor_->watchdogDelay(now, wall_now);
    if (due < 0.0 && watchdog_delay_ == failsafe_period_) return;  // failsafe rate already
    watchdog_delay_ = due < 0.0 ? failsafe_period_ : due + kDeadlineMargin;
    watchdog_.setPeriod(ros::Duration(watchdog_delay_));  // reset: next expiry now + delay
  }

  void publish(const mpc::AttitudeThrustCommand& cmd, const ros::Time& stamp) {
    auto out = boost::make_shared<AttitudeThrust>();
    fillAttitudeThrust(cmd, stamp, command_frame_, out.get());
    command_pub_.publish(boost::shared_ptr<const AttitudeThrust>(out));
  }

  void publishPath(const ros::Time& stamp) {
    auto path = boost::make_shared<nav_msgs::Path>();
    fillPredictedPath(supervisor_->mpc().predictedPositions(),
                      supervisor_->parameters().prediction_dt, stamp, world_frame_, path.get());
    path_pub_.publish(boost::shared_ptr<const nav_msgs::Path>(path));
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    diagnoseLinearMpc(*supervisor_, *pairing_, stat);
  }

  std::mutex mutex_;
  std::shared_ptr<nodelet_support::SharedCallbackQueue> chain_queue_;  // outlives subs and timers
  std::string world_frame_, mav_;
  std::string command_frame_;  // mav_ + "/base_link", built once (not per command)
  std::unique_ptr<mpc::LinearMpcSupervisor> supervisor_;
  mpc::AdmittanceCoupling admittance_;  // its axis model (~admittance_config_files)
  std::unique_ptr<mpc::ReferencePairing> pairing_;
  std::unique_ptr<LinearMpcStep> step_;  // the chain's per-message work (conversion + core)
  boost::shared_ptr<AttitudeThrust> next_command_;          // see nextCommand()
  mpc::MpcReferenceTrajectory trajectory_;                  // conversion buffer, reused
  std::vector<nodelet_support::TrajectorySample> samples_;  // conversion buffer, reused
  ros::Publisher command_pub_, path_pub_;
  ros::Subscriber odometry_sub_, reference_sub_, trajectory_sub_, wrench_sub_, admittance_sub_;
  ros::Timer watchdog_;            // odometry deadline / failsafe-rate timer (onWatchdog)
  bool watchdog_started_ = false;  // by the first usable odometry
  double failsafe_period_ = 0.0;   // s, 1 / failsafe_rate
  double watchdog_delay_ = 0.0;    // s, the watchdog's current period
  ros::WallTimer pairing_timer_;
  std::unique_ptr<nodelet_support::ComponentDiagnostics> diagnostics_;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::LinearMpcNodelet, nodelet::Nodelet)
