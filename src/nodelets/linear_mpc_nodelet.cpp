// LinearMpc: thin ROS wrapper of control::LinearMpc (position and attitude control).
// odometry (twist in the body frame, nav_msgs convention) + reference (PoseStamped) |
// reference_trajectory (MultiDOFJointTrajectory) [+ external_wrench] -> command/attitude_thrust
// once per odometry message (stamp = odometry stamp), predicted_trajectory, diagnostics.
// Untrusted input never reaches the motors: a bad reference is refused and the last safe one is
// held; stale or bad odometry gets the failsafe command (level, hover thrust, slow descent), as
// does a stream that stops (timer). Every case is logged (throttled) and counted.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>

#include <Eigen/Geometry>
#include <boost/make_shared.hpp>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <pluginlib/class_list_macros.hpp>
#include <string>

#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/control/linear_mpc.h"
#include "passive_force_control/control/linear_mpc_failsafe.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;              // s between repeats of one kind of log line
constexpr double kQuaternionTolerance = 1e-2;  // | |q| - 1 | beyond this is a bad message

bool finite(const geometry_msgs::Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
bool finite(const geometry_msgs::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
Eigen::Vector3d toEigen(const geometry_msgs::Point& p) {
  return {p.x, p.y, p.z};
}
Eigen::Vector3d toEigen(const geometry_msgs::Vector3& v) {
  return {v.x, v.y, v.z};
}

// A usable orientation: finite and close to unit norm (then normalized).
bool toQuaternion(const geometry_msgs::Quaternion& m, Eigen::Quaterniond* q) {
  return model::normalizedUnitQuaternion(Eigen::Quaterniond(m.w, m.x, m.y, m.z),
                                         kQuaternionTolerance, q);
}
}  // namespace

class LinearMpcNodelet : public nodelet::Nodelet {
 private:
  struct Counters {
    unsigned commands = 0;
    unsigned rejected_reference = 0;
    unsigned rejected_trajectory = 0;
    unsigned rejected_odometry = 0;
    unsigned stale_odometry = 0;
    unsigned odometry_backwards = 0;
    unsigned rejected_wrench = 0;
    unsigned failsafe_commands = 0;
    double last_solve_us = 0.0;
    double max_solve_us = 0.0;
    double mean_solve_us = 0.0;
    std::string last_rejection = "none";
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("world_frame", world_frame_, "world");
    const std::string ns = nh.getNamespace();
    if (!pnh.getParam("mav_name", mav_) && !nh.getParam("mav_name", mav_)) {
      mav_ = ns.substr(ns.find_last_of('/') + 1);
    }
    std::string config_file, vehicle_file;
    pnh.param<std::string>("config_file", config_file, "");
    pnh.param<std::string>("vehicle_config", vehicle_file, "");
    try {
      const model::FireflyParameters vehicle =
          vehicle_file.empty() ? model::FireflyParameters()
                               : model::FireflyParameters::fromYamlFile(vehicle_file);
      if (config_file.empty()) {
        params_ = control::LinearMpcParameters::defaultsFor(vehicle);
      } else {
        const ParameterReader reader = ParameterReader::fromFile(config_file);
        params_ = control::LinearMpcParameters::fromYaml(reader, vehicle);
        safety_ = control::LinearMpcSafetyParameters::fromYaml(reader);
      }
      applyRosOverrides(pnh);
      mpc_ = std::make_unique<control::LinearMpc>(params_);
    } catch (const ParameterError& e) {
      NODELET_FATAL("linear MPC: bad configuration (%s): %s", config_file.c_str(), e.what());
      throw;
    }
    command_pub_ = nh.advertise<AttitudeThrust>("command/attitude_thrust", 10);
    path_pub_ = nh.advertise<nav_msgs::Path>("predicted_trajectory", 2);
    odometry_sub_ = nh.subscribe("odometry", 10, &LinearMpcNodelet::onOdometry, this,
                                 ros::TransportHints().tcpNoDelay());
    reference_sub_ = nh.subscribe("reference", 10, &LinearMpcNodelet::onReference, this);
    trajectory_sub_ =
        nh.subscribe("reference_trajectory", 10, &LinearMpcNodelet::onTrajectory, this);
    if (params_.disturbance_source == control::DisturbanceSource::kExternal) {
      wrench_sub_ = nh.subscribe("external_wrench", 10, &LinearMpcNodelet::onWrench, this);
    }
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID(mav_);
    updater_->add("linear mpc " + mav_, this, &LinearMpcNodelet::diagnose);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const auto&) {
      std::lock_guard<std::mutex> lock(mutex_);
      updater_->force_update();
    });
    failsafe_timer_ = nh.createTimer(ros::Duration(1.0 / safety_.failsafe_rate),
                                     &LinearMpcNodelet::onFailsafeTimer, this);
    NODELET_INFO("linear MPC %s: %d x %.2f s horizon, solver %s (warm start %s), disturbance %s",
                 mav_.c_str(), params_.horizon_steps, params_.prediction_dt, mpc_->solverName(),
                 params_.warm_start ? "on" : "off", control::toString(params_.disturbance_source));
  }

  // Individual ROS params may override the YAML (validated again by the core).
  void applyRosOverrides(ros::NodeHandle& pnh) {
    std::string source;
    if (pnh.getParam("disturbance_source", source)) {
      if (source == "none") {
        params_.disturbance_source = control::DisturbanceSource::kNone;
      } else if (source == "observer") {
        params_.disturbance_source = control::DisturbanceSource::kObserver;
      } else if (source == "external_wrench") {
        params_.disturbance_source = control::DisturbanceSource::kExternal;
      } else {
        throw ParameterError("~disturbance_source",
                             "must be none, observer or external_wrench, got '" + source + "'");
      }
    }
    std::string solver;
    if (pnh.getParam("solver", solver)) {
      if (solver == "qpoases") {
        params_.solver = control::MpcSolverType::kQpOases;
      } else if (solver == "proxqp") {
        params_.solver = control::MpcSolverType::kProxQp;
      } else {
        throw ParameterError("~solver", "must be qpoases or proxqp, got '" + solver + "'");
      }
    }
    pnh.param("odometry_timeout", safety_.odometry_timeout, safety_.odometry_timeout);
    pnh.param("failsafe_hover_time", safety_.failsafe_hover_time, safety_.failsafe_hover_time);
    try {
      params_.validate();
      safety_.validate();
    } catch (const ParameterError& e) {
      throw ParameterError("~" + e.key(), e.reason());
    }
  }

  void reject(unsigned* counter, const std::string& why) {
    ++*counter;
    counters_.last_rejection = why;
  }

  void onReference(const geometry_msgs::PoseStampedConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    control::MpcReferencePoint r;
    Eigen::Quaterniond q;
    if (!msg->header.frame_id.empty() && msg->header.frame_id != world_frame_) {
      reject(&counters_.rejected_reference, "reference frame '" + msg->header.frame_id + "'");
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: reference in frame '%s', expected '%s': refused, "
                            "holding the last safe reference",
                            mav_.c_str(), msg->header.frame_id.c_str(), world_frame_.c_str());
      return;
    }
    if (!finite(msg->pose.position) || !toQuaternion(msg->pose.orientation, &q)) {
      reject(&counters_.rejected_reference, "reference not finite or bad quaternion");
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: reference with NaN/Inf or a non-unit quaternion: "
                            "refused, holding the last safe reference",
                            mav_.c_str());
      return;
    }
    r.position = toEigen(msg->pose.position);
    r.yaw = model::yawFromQuaternion(q);
    const control::ReferenceCheck check = control::checkReference(r, safety_.flight_volume);
    if (check != control::ReferenceCheck::kAccepted || !mpc_->setReference(r)) {
      reject(&counters_.rejected_reference, std::string("reference ") + control::toString(check));
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: reference (%.2f, %.2f, %.2f) %s: refused, holding "
                            "the last safe reference",
                            mav_.c_str(), r.position.x(), r.position.y(), r.position.z(),
                            control::toString(check));
      return;
    }
    has_reference_ = true;
  }

  void onTrajectory(const trajectory_msgs::MultiDOFJointTrajectoryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto refuse = [&](const std::string& why) {
      reject(&counters_.rejected_trajectory, "trajectory: " + why);
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: reference_trajectory refused (%s), holding the "
                            "last safe reference",
                            mav_.c_str(), why.c_str());
    };
    if (!msg->header.frame_id.empty() && msg->header.frame_id != world_frame_) {
      return refuse("frame '" + msg->header.frame_id + "'");
    }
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
      control::MpcReferencePoint r;
      Eigen::Quaterniond q;
      if (!finite(point.transforms[0].translation) ||
          !toQuaternion(point.transforms[0].rotation, &q)) {
        return refuse("NaN/Inf or non-unit quaternion");
      }
      r.position = toEigen(point.transforms[0].translation);
      r.yaw = model::yawFromQuaternion(q);
      if (!point.velocities.empty()) r.velocity = toEigen(point.velocities[0].linear);
      if (!point.accelerations.empty()) r.acceleration = toEigen(point.accelerations[0].linear);
      trajectory_.append(start + point.time_from_start.toSec(), r);
    }
    const control::ReferenceCheck check = trajectory_.check(safety_.flight_volume);
    if (check != control::ReferenceCheck::kAccepted) return refuse(control::toString(check));
    if (!mpc_->setTrajectory(trajectory_)) return refuse("not finite");
    has_reference_ = true;
  }

  void onWrench(const geometry_msgs::WrenchStampedConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (msg->header.frame_id != world_frame_ || !finite(msg->wrench.force) ||
        msg->header.stamp.isZero()) {
      reject(&counters_.rejected_wrench, "external_wrench not finite, unstamped or not in world");
      NODELET_WARN_THROTTLE(kThrottle,
                            "%s: external_wrench refused (NaN/Inf, zero stamp or "
                            "frame '%s' instead of '%s'); the observer carries the offset",
                            mav_.c_str(), msg->header.frame_id.c_str(), world_frame_.c_str());
      return;
    }
    mpc_->setMeasuredForce(toEigen(msg->wrench.force), msg->header.stamp.toSec());
  }

  void onOdometry(const nav_msgs::OdometryConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    model::RigidBodyState state;
    Eigen::Quaterniond q;
    std::string problem;
    if (!finite(msg->pose.pose.position) || !finite(msg->twist.twist.linear) ||
        !finite(msg->twist.twist.angular) || !toQuaternion(msg->pose.pose.orientation, &q)) {
      problem = "NaN/Inf or a non-unit quaternion";
      ++counters_.rejected_odometry;
    } else if (!msg->header.frame_id.empty() && msg->header.frame_id != world_frame_) {
      problem = "frame '" + msg->header.frame_id + "' instead of '" + world_frame_ + "'";
      ++counters_.rejected_odometry;
    } else if (msg->header.stamp.isZero()) {
      problem = "zero stamp";
      ++counters_.rejected_odometry;
    } else if ((now - msg->header.stamp).toSec() > safety_.odometry_timeout) {
      problem = "stale (" + std::to_string((now - msg->header.stamp).toSec()) + " s old)";
      ++counters_.stale_odometry;
    } else if (has_odometry_ && msg->header.stamp <= last_odometry_stamp_) {
      problem = "stamp not after the previous one";
      ++counters_.odometry_backwards;
    }
    if (!problem.empty()) {
      counters_.last_rejection = "odometry " + problem;
      NODELET_ERROR_THROTTLE(kThrottle,
                             "%s: odometry %s: not used; failsafe command (level, "
                             "hover thrust, then slow descent)",
                             mav_.c_str(), problem.c_str());
      // Still one command per odometry message: the hardware link waits for it.
      publishFailsafe(msg->header.stamp.isZero() ? now : msg->header.stamp, now);
      return;
    }
    state.position = toEigen(msg->pose.pose.position);
    state.orientation = q;
    state.velocity = q * toEigen(msg->twist.twist.linear);  // body -> world
    state.angular_velocity = toEigen(msg->twist.twist.angular);
    const double t = msg->header.stamp.toSec();
    if (!has_reference_ && !holding_initial_) {
      // No reference yet: hold where the vehicle is.
      control::MpcReferencePoint hold;
      hold.position = state.position;
      hold.yaw = model::yawFromQuaternion(q);
      mpc_->setReference(hold);
      holding_initial_ = true;
      NODELET_INFO("%s: no reference yet, holding (%.2f, %.2f, %.2f)", mav_.c_str(),
                   hold.position.x(), hold.position.y(), hold.position.z());
    }
    if (lost_since_) {
      NODELET_WARN("%s: odometry back after %.2f s, MPC resumes", mav_.c_str(),
                   (now - *lost_since_).toSec());
      mpc_->reset();
      lost_since_.reset();
    }
    const auto start = std::chrono::steady_clock::now();
    const control::AttitudeThrustCommand cmd = mpc_->computeCommand(state, t);
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
    has_odometry_ = true;
    last_odometry_stamp_ = msg->header.stamp;
    last_good_odometry_time_ = now;
    last_good_wall_ = ros::WallTime::now();
    if (mpc_->lastSolve().fallback) {
      NODELET_WARN_THROTTLE(kThrottle, "%s: QP solver failed, saturated LQR fallback (%d so far)",
                            mav_.c_str(), mpc_->fallbackCount());
    }
    counters_.last_solve_us = us;
    counters_.max_solve_us = std::max(counters_.max_solve_us, us);
    ++counters_.commands;
    counters_.mean_solve_us += (us - counters_.mean_solve_us) / counters_.commands;
    publish(cmd, msg->header.stamp);
    if (path_pub_.getNumSubscribers() > 0) publishPath(msg->header.stamp);
  }

  void onFailsafeTimer(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!has_odometry_) return;  // never armed: nothing to keep in the air
    const ros::Time now = ros::Time::now();
    // Both clocks must agree that the stream is gone: in a lockstep simulation /clock may run
    // a few steps ahead of the odometry being processed (ROS time only), and a paused
    // simulation has no stream without anything being wrong (wall time only).
    if ((now - last_good_odometry_time_).toSec() <= safety_.odometry_timeout ||
        (ros::WallTime::now() - last_good_wall_).toSec() <= safety_.odometry_timeout) {
      return;
    }
    if (!lost_since_) lost_since_ = last_good_odometry_time_;
    NODELET_ERROR_THROTTLE(kThrottle,
                           "%s: no usable odometry for %.2f s: level attitude, hover "
                           "thrust for %.1f s, then slow descent",
                           mav_.c_str(), (now - last_good_odometry_time_).toSec(),
                           safety_.failsafe_hover_time);
    publishFailsafe(now, now);
  }

  void publishFailsafe(const ros::Time& stamp, const ros::Time& now) {
    if (!lost_since_) lost_since_ = has_odometry_ ? last_good_odometry_time_ : now;
    ++counters_.failsafe_commands;
    publish(control::failsafeCommand(params_, safety_, (now - *lost_since_).toSec()), stamp);
  }

  void publish(const control::AttitudeThrustCommand& cmd, const ros::Time& stamp) {
    auto out = boost::make_shared<AttitudeThrust>();
    out->header.stamp = stamp;
    out->header.frame_id = mav_ + "/base_link";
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
    const auto& points = mpc_->predictedPositions();
    path->poses.resize(points.size());
    for (std::size_t k = 0; k < points.size(); ++k) {
      auto& pose = path->poses[k];
      pose.header.frame_id = world_frame_;
      pose.header.stamp = stamp + ros::Duration(k * params_.prediction_dt);
      pose.pose.position.x = points[k].x();
      pose.pose.position.y = points[k].y();
      pose.pose.position.z = points[k].z();
      pose.pose.orientation.w = 1.0;
    }
    path_pub_.publish(boost::shared_ptr<const nav_msgs::Path>(path));
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    if (lost_since_) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no usable odometry: failsafe");
    } else if (!has_odometry_) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "waiting for odometry");
    } else if (mpc_->lastSolve().fallback) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "QP failed: LQR fallback");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "tracking");
    }
    stat.add("solver", mpc_->solverName());
    stat.add("disturbance_source", control::toString(params_.disturbance_source));
    stat.add("commands", counters_.commands);
    stat.add("solve_time_last_us", counters_.last_solve_us);
    stat.add("solve_time_mean_us", counters_.mean_solve_us);
    stat.add("solve_time_max_us", counters_.max_solve_us);
    stat.add("solver_iterations_last", mpc_->lastSolve().iterations);
    stat.add("fallback_count", mpc_->fallbackCount());
    stat.add("failsafe_commands", counters_.failsafe_commands);
    stat.add("rejected_reference", counters_.rejected_reference);
    stat.add("rejected_trajectory", counters_.rejected_trajectory);
    stat.add("rejected_odometry", counters_.rejected_odometry);
    stat.add("stale_odometry", counters_.stale_odometry);
    stat.add("odometry_backwards", counters_.odometry_backwards);
    stat.add("rejected_wrench", counters_.rejected_wrench);
    stat.add("last_rejection", counters_.last_rejection);
    const Eigen::Vector3d& d = mpc_->disturbance();
    stat.addf("disturbance_accel", "%.3f %.3f %.3f", d.x(), d.y(), d.z());
  }

  std::mutex mutex_;
  std::string world_frame_;
  std::string mav_;
  control::LinearMpcParameters params_;
  control::LinearMpcSafetyParameters safety_;
  std::unique_ptr<control::LinearMpc> mpc_;
  control::MpcReferenceTrajectory trajectory_;
  Counters counters_;
  bool has_reference_ = false;
  bool holding_initial_ = false;
  bool has_odometry_ = false;
  ros::Time last_odometry_stamp_;
  ros::Time last_good_odometry_time_;  // ROS time of the last odometry the MPC used
  ros::WallTime last_good_wall_;
  std::optional<ros::Time> lost_since_;

  ros::Publisher command_pub_;
  ros::Publisher path_pub_;
  ros::Subscriber odometry_sub_;
  ros::Subscriber reference_sub_;
  ros::Subscriber trajectory_sub_;
  ros::Subscriber wrench_sub_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  ros::WallTimer diagnostics_timer_;
  ros::Timer failsafe_timer_;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::LinearMpcNodelet, nodelet::Nodelet)
