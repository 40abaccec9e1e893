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
#include <sstream>
#include <string>
#include <vector>

#include "passive_force_control/AdmittanceStatus.h"
#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/mpc/linear_mpc_supervisor.h"
#include "passive_force_control/mpc/reference_pairing.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/nodelet_support/odometry_conversion.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;  // s between repeats of one kind of log line
using nodelet_support::kOdometryQuaternionTolerance;

// A usable reference pose (position, quaternion) from a message.
template <typename Position>
bool toReferencePoint(const Position& p, const geometry_msgs::Quaternion& q,
                      mpc::MpcReferencePoint* r) {
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
  tf2::fromMsg(p, position);
  tf2::fromMsg(q, orientation);
  return mpc::referenceFromPose(position, orientation, kOdometryQuaternionTolerance, r);
}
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
    diagnostics_ = std::make_unique<nodelet_support::ComponentDiagnostics>(
        nh, pnh, getName(), mav_, "linear mpc " + mav_,
        [this](diagnostic_updater::DiagnosticStatusWrapper& s) { diagnose(s); }, &mutex_);
    std::string describe = "defaults";
    try {
      const std::string vehicle_file = pnh.param<std::string>("vehicle_config", "");
      const model::FireflyParameters vehicle =
          vehicle_file.empty() ? model::FireflyParameters()
                               : model::FireflyParameters::fromYamlFile(vehicle_file);
      mpc::LinearMpcParameters params = mpc::LinearMpcParameters::defaultsFor(vehicle);
      mpc::LinearMpcSafetyParameters safety;
      if (pnh.hasParam("config_files") || pnh.hasParam("config_file")) {
        const LayeredConfig config = nodelet_support::loadComponentConfig(pnh);
        describe = config.describe();
        params = mpc::LinearMpcParameters::fromYaml(config.reader(), vehicle);
        safety = mpc::LinearMpcSafetyParameters::fromYaml(config.reader());
      }
      applyPrivateOverrides(pnh, &params, &safety);
      // The admittance controller's axes (the same files it loads): the MPC predicts its
      // compliant reference with them (docs/control_design.md).
      std::string admittance_files;
      if (privateParam(pnh, "admittance_config_files", "a space-separated list of files",
                       &admittance_files)) {
        std::stringstream list(admittance_files);
        std::vector<std::string> files;
        for (std::string f; list >> f;) files.push_back(f);
        admittance_.readModel(LayeredConfig::fromFiles(files).reader());
      }
      supervisor_ = std::make_unique<mpc::LinearMpcSupervisor>(params, safety);
      mpc::ReferencePairingParameters pairing;
      pnh.param("wait_for_reference", pairing.wait_for_reference, false);
      pnh.param("wait_for_first_reference", pairing.wait_for_first_reference, false);
      pnh.param("reference_timeout", pairing.reference_timeout, pairing.reference_timeout);
      pnh.param("reference_startup_timeout", pairing.startup_timeout, pairing.startup_timeout);
      pairing_ = std::make_unique<mpc::ReferencePairing>(pairing);
    } catch (const ParameterError& e) {
      NODELET_ERROR("linear MPC %s: configuration refused (%s): %s", mav_.c_str(), describe.c_str(),
                    e.what());
      diagnostics_->refuse(e.what());
      return;
    }
    const mpc::LinearMpcParameters& params = supervisor_->parameters();
    command_pub_ = nh.advertise<AttitudeThrust>("command/attitude_thrust", 10);
    path_pub_ = nh.advertise<nav_msgs::Path>("predicted_trajectory", 2);
    odometry_sub_ = nh.subscribe("odometry", 10, &LinearMpcNodelet::onOdometry, this,
                                 ros::TransportHints().tcpNoDelay());
    reference_sub_ = nh.subscribe("reference", 10, &LinearMpcNodelet::onReference, this);
    trajectory_sub_ =
        nh.subscribe("reference_trajectory", 10, &LinearMpcNodelet::onTrajectory, this);
    // The estimator's wrench and the admittance's state (in-process, zero-copy): the observer
    // source takes the admitted force as known while engaged (docs/control_design.md).
    if (params.disturbance_source != mpc::DisturbanceSource::kNone) {
      wrench_sub_ = nh.subscribe("external_wrench", 10, &LinearMpcNodelet::onWrench, this);
    }
    if (params.disturbance_source == mpc::DisturbanceSource::kObserver &&
        params.admittance_known_force) {
      admittance_sub_ = nh.subscribe("status", 10, &LinearMpcNodelet::onAdmittanceStatus, this);
    }
    watchdog_ = nh.createTimer(ros::Duration(1.0 / supervisor_->safety().failsafe_rate),
                               &LinearMpcNodelet::onWatchdog, this);
    if (pairing_->parameters().waits()) {
      // Wall clock: in lockstep the simulated clock stands still while a step waits.
      const double period = std::min(0.05, pairing_->parameters().reference_timeout / 5.0);
      pairing_timer_ =
          nh.createWallTimer(ros::WallDuration(period), &LinearMpcNodelet::onPairingTimer, this);
    }
    NODELET_INFO("linear MPC %s (%s): %d x %.2f s, %s (warm start %s), disturbance %s",
                 mav_.c_str(), describe.c_str(), params.horizon_steps, params.prediction_dt,
                 supervisor_->mpc().solverName(), params.warm_start ? "on" : "off",
                 mpc::toString(params.disturbance_source));
    if (pairing_->parameters().waits()) {
      NODELET_INFO(
          "linear MPC %s: command for odometry k waits for %s (at most %.2f s wall, "
          "%.1f s for the first)",
          mav_.c_str(),
          pairing_->parameters().wait_for_reference ? "the reference stamped k"
                                                    : "the first reference",
          pairing_->parameters().reference_timeout, pairing_->parameters().startup_timeout);
    }
  }

  // The private parameters that predate `~overrides` (validated again by the core). A value of
  // the wrong type is refused, not silently ignored.
  template <typename T>
  static bool privateParam(ros::NodeHandle& pnh, const std::string& key, const char* kind,
                           T* value) {
    if (!pnh.hasParam(key)) return false;
    if (!pnh.getParam(key, *value)) throw ParameterError("~" + key, std::string("must be ") + kind);
    return true;
  }

  static void applyPrivateOverrides(ros::NodeHandle& pnh, mpc::LinearMpcParameters* params,
                                    mpc::LinearMpcSafetyParameters* safety) {
    std::string text;
    if (privateParam(pnh, "disturbance_source", "a string", &text)) {
      params->disturbance_source = mpc::parseDisturbanceSource(text, "~disturbance_source");
    }
    if (privateParam(pnh, "solver", "a string", &text)) {
      params->solver = mpc::parseSolverType(text, "~solver");
    }
    privateParam(pnh, "odometry_timeout", "a number", &safety->odometry_timeout);
    privateParam(pnh, "failsafe_hover_time", "a number", &safety->failsafe_hover_time);
    try {
      params->validate();
      safety->validate();
    } catch (const ParameterError& e) {
      throw ParameterError("~" + e.key(), e.reason());
    }
  }

  bool inWorld(const std::string& frame) const { return frame.empty() || frame == world_frame_; }

  void onReference(const geometry_msgs::PoseStampedConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    mpc::MpcReferencePoint r;
    const geometry_msgs::Point& p = msg->pose.position;
    std::string why;
    if (!inWorld(msg->header.frame_id)) {
      why = "in frame '" + msg->header.frame_id + "', expected '" + world_frame_ + "'";
    } else if (!toReferencePoint(msg->pose.position, msg->pose.orientation, &r)) {
      why = "not finite or bad quaternion";
    }
    if (!why.empty()) {
      supervisor_->countRejectedReference("reference " + why);
    } else if (const auto check = supervisor_->setReference(r);
               check != mpc::ReferenceCheck::kAccepted) {
      why = mpc::toString(check);  // counted by the supervisor
    }
    if (!why.empty()) {
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: reference (%.2f, %.2f, %.2f) %s: refused, holding the last safe "
                            "reference",
                            mav_.c_str(), p.x, p.y, p.z, why.c_str());
    }
    // Refused or not, the admittance has answered this step: its command may be computed.
    if (const auto held = pairing_->onReference(msg->header.stamp.toSec())) compute(*held);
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
    if (!inWorld(msg->header.frame_id)) return refuse("frame '" + msg->header.frame_id + "'");
    if (msg->points.empty()) return refuse("no points");
    const double start =
        msg->header.stamp.isZero() ? ros::Time::now().toSec() : msg->header.stamp.toSec();
    trajectory_.clear();
    trajectory_.reserve(msg->points.size());
    for (const auto& point : msg->points) {
      if (point.transforms.size() != 1 || point.velocities.size() > 1 ||
          point.accelerations.size() > 1) {
        return refuse("each point needs 1 transform and at most 1 velocity/acceleration");
      }
      mpc::MpcReferencePoint r;
      if (!toReferencePoint(point.transforms[0].translation, point.transforms[0].rotation, &r)) {
        return refuse("NaN/Inf or non-unit quaternion");
      }
      if (!point.velocities.empty()) tf2::fromMsg(point.velocities[0].linear, r.velocity);
      if (!point.accelerations.empty()) tf2::fromMsg(point.accelerations[0].linear, r.acceleration);
      trajectory_.append(start + point.time_from_start.toSec(), r);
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

  void onAdmittanceStatus(const AdmittanceStatusConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    mpc::AdmittanceCoupling state = admittance_;  // its axis model
    state.engaged = msg->state == AdmittanceStatus::ENGAGED;
    for (int i = 0; i < 3; ++i) {
      state.axis_enabled[i] = msg->axis_enabled[i];
      state.force_offset[i] = msg->wrench_offset[i];
      state.offset[i] = msg->offset[i];
      state.offset_rate[i] = msg->offset_rate[i];
      state.admitted_force[i] = msg->admitted_wrench[i];
    }
    state.time = msg->header.stamp.toSec();
    if (msg->header.stamp.isZero() || !supervisor_->mpc().setAdmittanceState(state)) {
      supervisor_->countRejectedWrench("admittance status not finite or unstamped");
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: admittance status refused (NaN/Inf offset or zero stamp); the "
                            "observer carries the whole force",
                            mav_.c_str());
    }
  }

  void onOdometry(const nav_msgs::OdometryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    nodelet_support::OdometryState s;
    const nodelet_support::OdometryProblem problem =
        nodelet_support::odometryFromMsg(*msg, world_frame_, kOdometryQuaternionTolerance, &s);
    mpc::SupervisorStep step;
    if (problem != nodelet_support::OdometryProblem::kNone) {
      const std::string why =
          problem == nodelet_support::OdometryProblem::kWrongFrame
              ? "frame '" + msg->header.frame_id + "' instead of '" + world_frame_ + "'"
              : nodelet_support::toString(problem);
      step = supervisor_->onUnusableOdometry(why, now.toSec());
      report(step);
      // Still one command per odometry message: the hardware link waits for it.
      publish(step.command, msg->header.stamp.isZero() ? now : msg->header.stamp);
      return;
    }
    held_stamp_ = msg->header.stamp;  // the pairing holds (or releases) this newest sample
    const auto released =
        pairing_->onOdometry({s.position, s.velocity_world, s.orientation, s.angular_velocity_body},
                             s.stamp, ros::WallTime::now().toSec());
    if (released) compute(*released);
  }

  // The command for a released odometry sample (the newest one: its stamp is held_stamp_).
  void compute(const mpc::PairedOdometry& odometry) {
    if (odometry.release != mpc::PairingRelease::kPaired) {
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: odometry %.3f: %s; command from the last reference (%u such "
                            "fallbacks)",
                            mav_.c_str(), odometry.stamp, mpc::toString(odometry.release),
                            pairing_->counters().timeouts);
    }
    const mpc::SupervisorStep step = supervisor_->onOdometry(
        odometry.state, odometry.stamp, ros::Time::now().toSec(), ros::WallTime::now().toSec());
    report(step);
    publish(step.command, held_stamp_);
    if (!step.failsafe && path_pub_.getNumSubscribers() > 0) publishPath(held_stamp_);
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
    const auto command = supervisor_->onWatchdog(now.toSec(), ros::WallTime::now().toSec());
    if (!command) return;
    NODELET_ERROR_THROTTLE(kThrottle,
                           "%s: no usable odometry for %.2f s: level attitude, hover thrust for "
                           "%.1f s, then slow descent",
                           mav_.c_str(), supervisor_->silence(now.toSec()),
                           supervisor_->safety().failsafe_hover_time);
    publish(*command, now);
  }

  void publish(const mpc::AttitudeThrustCommand& cmd, const ros::Time& stamp) {
    auto out = boost::make_shared<AttitudeThrust>();
    out->header.stamp = stamp;
    out->header.frame_id = command_frame_;
    out->roll = cmd.roll;
    out->pitch = cmd.pitch;
    out->yaw_rate = cmd.yaw_rate;
    out->thrust = cmd.thrust;
    command_pub_.publish(boost::shared_ptr<const AttitudeThrust>(out));
  }

  void publishPath(const ros::Time& stamp) {
    auto path = boost::make_shared<nav_msgs::Path>();
    path->header.stamp = stamp;
    path->header.frame_id = world_frame_;
    const auto& points = supervisor_->mpc().predictedPositions();
    path->poses.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      auto& pose = path->poses[k];
      pose.header.frame_id = world_frame_;
      pose.header.stamp = stamp + ros::Duration(k * supervisor_->parameters().prediction_dt);
      pose.pose.position = tf2::toMsg(points[k]);
      pose.pose.orientation.w = 1.0;
    }
    path_pub_.publish(boost::shared_ptr<const nav_msgs::Path>(path));
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const mpc::LinearMpc& mpc = supervisor_->mpc();
    const mpc::SupervisorCounters& c = supervisor_->counters();
    const char* summary = "";
    stat.summary(static_cast<std::uint8_t>(supervisor_->health(&summary)), summary);
    stat.add("solver", mpc.solverName());
    stat.add("disturbance_source", mpc::toString(mpc.parameters().disturbance_source));
    for (const auto& [name, value] : c.named()) stat.add(name, value);
    stat.add("solve_time_last_us", c.last_solve_us);
    stat.add("solve_time_mean_us", c.mean_solve_us);
    stat.add("solve_time_max_us", c.max_solve_us);
    stat.add("solver_iterations_last", mpc.lastSolve().iterations);
    stat.add("fallback_count", mpc.fallbackCount());
    stat.add("last_rejection", c.last_rejection);
    const mpc::PairingCounters& p = pairing_->counters();
    stat.add("chain_wait_for_reference", pairing_->parameters().wait_for_reference);
    stat.add("chain_paired", p.paired);
    stat.add("chain_reference_timeouts", p.timeouts);
    stat.add("chain_superseded_odometry", p.superseded);
    stat.add("chain_unmatched_references", p.unmatched_references);
    const Eigen::Vector3d& d = mpc.disturbance();
    stat.addf("disturbance_accel", "%.3f %.3f %.3f", d.x(), d.y(), d.z());
    const Eigen::Vector3d& known = mpc.knownDisturbance();
    stat.addf("known_disturbance_accel", "%.3f %.3f %.3f", known.x(), known.y(), known.z());
  }

  std::mutex mutex_;
  std::string world_frame_, mav_;
  std::string command_frame_;  // mav_ + "/base_link", built once (not per command)
  std::unique_ptr<mpc::LinearMpcSupervisor> supervisor_;
  mpc::AdmittanceCoupling admittance_;  // its axis model (~admittance_config_files)
  std::unique_ptr<mpc::ReferencePairing> pairing_;
  ros::Time held_stamp_;                    // header stamp of the newest usable odometry
  mpc::MpcReferenceTrajectory trajectory_;  // conversion buffer, reused
  ros::Publisher command_pub_, path_pub_;
  ros::Subscriber odometry_sub_, reference_sub_, trajectory_sub_, wrench_sub_, admittance_sub_;
  ros::Timer watchdog_;
  ros::WallTimer pairing_timer_;
  std::unique_ptr<nodelet_support::ComponentDiagnostics> diagnostics_;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::LinearMpcNodelet, nodelet::Nodelet)
