// AdmittanceController: thin ROS wrapper of control::AdmittanceController (paper V).
// external_wrench (world force, torque.z about z_B) + desired_pose | desired_trajectory +
// odometry -> reference (PoseStamped for LinearMpc, one per wrench sample), status, a marker of
// the virtual spring, diagnostics; services ~engage, ~disengage, ~recalibrate, ~reset.
// Every input is checked; a rejected message is logged (throttled) and counted, never used.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>
#include <trajectory_msgs/MultiDOFJointTrajectory.h>
#include <visualization_msgs/Marker.h>

#include <Eigen/Geometry>
#include <boost/make_shared.hpp>
#include <cmath>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

#include "passive_force_control/AdmittanceStatus.h"
#include "passive_force_control/control/admittance_controller.h"
#include "passive_force_control/control/admittance_desired_trajectory.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;              // s between repeats of one kind of log line
constexpr double kQuaternionTolerance = 1e-2;  // | |q| - 1 | beyond this is a bad message
constexpr double kStampRebase = 1.0;           // s: a stamp this far backwards is a clock reset
constexpr int kMarkerDivider = 10;             // marker at control_rate / 10

bool finite(const geometry_msgs::Point& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
}
bool finite(const geometry_msgs::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

// A usable orientation: finite and close to unit norm (then normalized).
bool toQuaternion(const geometry_msgs::Quaternion& m, Eigen::Quaterniond* q) {
  return model::normalizedUnitQuaternion(Eigen::Quaterniond(m.w, m.x, m.y, m.z),
                                         kQuaternionTolerance, q);
}
}  // namespace

class AdmittanceControllerNodelet : public nodelet::Nodelet {
 private:
  using Controller = control::AdmittanceController;

  struct Counters {
    unsigned rejected_wrench = 0;
    unsigned rejected_desired = 0;
    unsigned rejected_odometry = 0;
    unsigned stale_events = 0;
    unsigned clock_resets = 0;
  };

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    pnh.param<std::string>("world_frame", world_frame_, "world");
    std::string ns = nh.getNamespace();
    if (!pnh.getParam("mav_name", mav_) && !nh.getParam("mav_name", mav_)) {
      mav_ = ns.substr(ns.find_last_of('/') + 1);
    }
    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID(mav_);
    updater_->add("admittance controller " + mav_, this, &AdmittanceControllerNodelet::diagnose);
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(1.0), [this](const auto&) {
      std::lock_guard<std::mutex> lock(mutex_);
      updater_->force_update();
    });

    std::string config_file;
    if (!pnh.getParam("config_file", config_file)) {
      config_error_ = "private parameter 'config_file' (admittance YAML) is missing";
    } else {
      try {
        parameters_ = control::AdmittanceParameters::fromYamlFile(config_file);
        overrideFromRos(pnh);
      } catch (const ParameterError& e) {
        config_error_ = std::string(e.what()) + " (in " + config_file + ")";
      }
    }
    if (!config_error_.empty()) {
      // Refused at load: nothing is subscribed, the diagnostics say why.
      NODELET_FATAL("AdmittanceController %s: configuration refused: %s", mav_.c_str(),
                    config_error_.c_str());
      updater_->force_update();
      return;
    }
    controller_ = std::make_unique<Controller>(parameters_);
    period_ = parameters_.controlPeriod();

    reference_pub_ = nh.advertise<geometry_msgs::PoseStamped>("reference", 10);
    status_pub_ = nh.advertise<AdmittanceStatus>("status", 10);
    marker_pub_ = nh.advertise<visualization_msgs::Marker>("virtual_spring_marker", 2);
    const auto hints = ros::TransportHints().tcpNoDelay();
    wrench_sub_ =
        nh.subscribe("external_wrench", 10, &AdmittanceControllerNodelet::onWrench, this, hints);
    pose_sub_ =
        nh.subscribe("desired_pose", 10, &AdmittanceControllerNodelet::onDesiredPose, this, hints);
    trajectory_sub_ = nh.subscribe("desired_trajectory", 2,
                                   &AdmittanceControllerNodelet::onDesiredTrajectory, this, hints);
    odometry_sub_ =
        nh.subscribe("odometry", 10, &AdmittanceControllerNodelet::onOdometry, this, hints);
    services_.push_back(
        pnh.advertiseService("engage", &AdmittanceControllerNodelet::onEngage, this));
    services_.push_back(
        pnh.advertiseService("disengage", &AdmittanceControllerNodelet::onDisengage, this));
    services_.push_back(
        pnh.advertiseService("recalibrate", &AdmittanceControllerNodelet::onRecalibrate, this));
    services_.push_back(pnh.advertiseService("reset", &AdmittanceControllerNodelet::onReset, this));
    watchdog_ =
        nh.createTimer(ros::Duration(period_), &AdmittanceControllerNodelet::onWatchdog, this);
    NODELET_INFO(
        "AdmittanceController %s: %s, %.0f Hz, k = [%g %g %g %g], enabled axes [%d %d %d %d], "
        "auto_engage %d, stale after %.3f s",
        mav_.c_str(), config_file.c_str(), parameters_.control_rate, parameters_.axes[0].stiffness,
        parameters_.axes[1].stiffness, parameters_.axes[2].stiffness, parameters_.axes[3].stiffness,
        parameters_.axes[0].enabled, parameters_.axes[1].enabled, parameters_.axes[2].enabled,
        parameters_.axes[3].enabled, parameters_.calibration.auto_engage,
        parameters_.stale_timeout);
  }

  // Individual ROS parameters may override the YAML (then everything is validated again).
  void overrideFromRos(ros::NodeHandle& pnh) {
    bool auto_engage = parameters_.calibration.auto_engage;
    if (pnh.getParam("auto_engage", auto_engage)) parameters_.calibration.auto_engage = auto_engage;
    pnh.getParam("stale_timeout", parameters_.stale_timeout);
    parameters_.validate();
  }

  // ---- inputs ---------------------------------------------------------------------------------

  void onWrench(const geometry_msgs::WrenchStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const Eigen::Vector4d w(msg->wrench.force.x, msg->wrench.force.y, msg->wrench.force.z,
                            msg->wrench.torque.z);
    if (!w.allFinite()) {
      return rejectWrench("external_wrench is not finite (NaN/Inf): ignored");
    }
    if (msg->header.frame_id != world_frame_) {
      return rejectWrench("external_wrench frame '" + msg->header.frame_id + "' is not '" +
                          world_frame_ + "': ignored");
    }
    const double stamp = msg->header.stamp.toSec();
    if (stamp <= 0.0) return rejectWrench("external_wrench has no stamp: ignored");

    int steps = 1;
    if (have_wrench_stamp_) {
      const double gap = stamp - last_wrench_stamp_;
      if (gap < -kStampRebase) {
        ++counters_.clock_resets;
        NODELET_WARN_THROTTLE(kThrottle,
                              "AdmittanceController %s: wrench stamps jumped back %.3f s "
                              "(clock reset?): restarting the time base",
                              mav_.c_str(), -gap);
        pending_time_ = 0.0;
      } else if (gap <= 0.0) {
        return rejectWrench("external_wrench stamp is not after the previous one: ignored");
      } else if (gap > parameters_.stale_timeout) {
        pending_time_ = 0.0;  // resuming after a gap: the hold already froze the reference
      } else {
        // One exact step per control period of elapsed stamp time (phase accumulator), so a
        // faster, slower or jittery stream keeps the law's time scale.
        pending_time_ += gap;
        steps = static_cast<int>(std::floor(pending_time_ / period_ + 0.5));
        pending_time_ -= steps * period_;
      }
    }
    have_wrench_stamp_ = true;
    last_wrench_stamp_ = stamp;
    last_wrench_arrival_ = ros::Time::now();
    have_wrench_ = true;
    if (stale_) {
      stale_ = false;
      NODELET_INFO("AdmittanceController %s: external_wrench stream live, reference released",
                   mav_.c_str());
    }

    control::AdmittancePose desired;
    if (!desiredAt(stamp, &desired)) {
      NODELET_WARN_THROTTLE(kThrottle,
                            "AdmittanceController %s: no desired_pose/desired_trajectory yet: no "
                            "reference",
                            mav_.c_str());
      return;
    }
    const control::AdmittanceVehicleState vehicle = vehicleAt(stamp);
    for (int i = 0; i < steps; ++i) {
      const control::AdmittanceOutput& out = controller_->step(w, desired, vehicle);
      if (out.transition != control::AdmittanceTransition::kNone) logTransition(out.transition);
    }
    publish(msg->header.stamp, controller_->output().reference);
  }

  void onDesiredPose(const geometry_msgs::PoseStamped::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    Eigen::Quaterniond q;
    if (!finite(msg->pose.position) || !toQuaternion(msg->pose.orientation, &q)) {
      return rejectDesired("desired_pose is not finite or its quaternion is not unit: ignored");
    }
    if (msg->header.frame_id != world_frame_) {
      return rejectDesired("desired_pose frame '" + msg->header.frame_id + "' is not '" +
                           world_frame_ + "': ignored");
    }
    desired_pose_.position =
        Eigen::Vector3d(msg->pose.position.x, msg->pose.position.y, msg->pose.position.z);
    desired_pose_.yaw = model::yawFromQuaternion(q);
    have_desired_pose_ = true;
    use_trajectory_ = false;
  }

  void onDesiredTrajectory(const trajectory_msgs::MultiDOFJointTrajectory::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (msg->header.frame_id != world_frame_ && !msg->header.frame_id.empty()) {
      return rejectDesired("desired_trajectory frame '" + msg->header.frame_id + "' is not '" +
                           world_frame_ + "': ignored");
    }
    const double start =
        msg->header.stamp.isZero() ? ros::Time::now().toSec() : msg->header.stamp.toSec();
    std::vector<control::AdmittanceDesiredTrajectory::Point> points;
    points.reserve(msg->points.size());
    for (std::size_t i = 0; i < msg->points.size(); ++i) {
      const auto& p = msg->points[i];
      if (p.transforms.size() != 1) {
        return rejectDesired("desired_trajectory point " + std::to_string(i) + " has " +
                             std::to_string(p.transforms.size()) +
                             " transforms (one joint expected): ignored");
      }
      const auto& t = p.transforms[0];
      Eigen::Quaterniond q;
      if (!finite(t.translation) || !toQuaternion(t.rotation, &q)) {
        return rejectDesired("desired_trajectory point " + std::to_string(i) +
                             " is not finite or its quaternion is not unit: ignored");
      }
      control::AdmittanceDesiredTrajectory::Point point;
      point.time = start + p.time_from_start.toSec();
      point.pose.position = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
      point.pose.yaw = model::yawFromQuaternion(q);
      points.push_back(point);
    }
    std::string why;
    if (!trajectory_.set(std::move(points), &why)) {
      return rejectDesired("desired_trajectory refused: " + why);
    }
    use_trajectory_ = true;
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    Eigen::Quaterniond q;
    if (!finite(msg->pose.pose.position) || !finite(msg->twist.twist.linear) ||
        !toQuaternion(msg->pose.pose.orientation, &q)) {
      return rejectOdometry("odometry is not finite or its quaternion is not unit: ignored");
    }
    if (msg->header.frame_id != world_frame_) {
      return rejectOdometry("odometry frame '" + msg->header.frame_id + "' is not '" +
                            world_frame_ + "': ignored");
    }
    const auto& p = msg->pose.pose.position;
    const auto& v = msg->twist.twist.linear;
    vehicle_.valid = true;
    vehicle_.position = Eigen::Vector3d(p.x, p.y, p.z);
    vehicle_.velocity = q * Eigen::Vector3d(v.x, v.y, v.z);  // twist is in the body frame
    odometry_stamp_ = msg->header.stamp.toSec();
  }

  bool desiredAt(double stamp, control::AdmittancePose* desired) const {
    if (use_trajectory_ && !trajectory_.empty()) {
      *desired = trajectory_.sample(stamp);
      return true;
    }
    if (have_desired_pose_) {
      *desired = desired_pose_;
      return true;
    }
    return false;
  }

  // The vehicle state counts only while fresh (hovering detection, collision retreat).
  control::AdmittanceVehicleState vehicleAt(double stamp) const {
    control::AdmittanceVehicleState v = vehicle_;
    v.valid = vehicle_.valid && std::abs(stamp - odometry_stamp_) < 0.5;
    return v;
  }

  // ---- watchdog: stale wrench stream -> hold --------------------------------------------------

  void onWatchdog(const ros::TimerEvent&) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ros::Time now = ros::Time::now();
    if (have_wrench_ && now < last_wrench_arrival_) last_wrench_arrival_ = now;  // clock reset
    if (!have_wrench_) {
      // No stream yet (the estimator is starting): idle, the reference is the desired pose.
      stale_ = true;
      NODELET_WARN_THROTTLE(kThrottle,
                            "AdmittanceController %s: waiting for the first external_wrench; "
                            "idle, reference = desired pose",
                            mav_.c_str());
      control::AdmittancePose desired;
      if (desiredAt(now.toSec(), &desired)) publish(now, controller_->referenceFor(desired), true);
      return;
    }
    const ros::Time since = last_wrench_arrival_;
    const bool stale = (now - since).toSec() > parameters_.stale_timeout;
    if (stale && !stale_) {
      stale_ = true;
      ++counters_.stale_events;
      controller_->hold();
      NODELET_WARN(
          "AdmittanceController %s: no external_wrench for %.3f s (> %.3f s): reference "
          "frozen (hold)",
          mav_.c_str(), (now - since).toSec(), parameters_.stale_timeout);
    }
    if (stale) {
      NODELET_WARN_THROTTLE(kThrottle, "AdmittanceController %s: external_wrench stale, holding",
                            mav_.c_str());
      if (have_reference_) publish(now, last_reference_, /*frozen=*/true);
    }
    if (++marker_tick_ >= kMarkerDivider) {
      marker_tick_ = 0;
      publishMarker(now);
    }
  }

  // ---- outputs --------------------------------------------------------------------------------

  void publish(const ros::Time& stamp, const control::AdmittancePose& reference,
               bool frozen = false) {
    auto ref = boost::make_shared<geometry_msgs::PoseStamped>();
    ref->header.stamp = stamp;
    ref->header.frame_id = world_frame_;
    ref->pose.position.x = reference.position.x();
    ref->pose.position.y = reference.position.y();
    ref->pose.position.z = reference.position.z();
    const Eigen::Quaterniond q = model::quaternionFromRollPitchYaw(0.0, 0.0, reference.yaw);
    ref->pose.orientation.w = q.w();
    ref->pose.orientation.x = q.x();
    ref->pose.orientation.y = q.y();
    ref->pose.orientation.z = q.z();
    reference_pub_.publish(geometry_msgs::PoseStamped::ConstPtr(ref));
    if (!frozen) {
      last_reference_ = reference;
      have_reference_ = true;
    }
    publishStatus(stamp);
  }

  void publishStatus(const ros::Time& stamp) {
    const control::AdmittanceOutput& out = controller_->output();
    const control::AdmittanceFsm& fsm = controller_->fsm();
    auto s = boost::make_shared<AdmittanceStatus>();
    s->header.stamp = stamp;
    s->header.frame_id = world_frame_;
    s->state = static_cast<std::uint8_t>(fsm.state());
    s->state_name = control::toString(fsm.state());
    s->last_transition = control::toString(fsm.lastTransition());
    s->stale_wrench = stale_;
    for (int i = 0; i < control::kAdmittanceAxisCount; ++i) {
      s->axis_enabled[i] = parameters_.axes[i].enabled;
      s->axis_active[i] = out.axis_active[i] && !stale_;
      s->axis_limited[i] = out.axis_limited[i];
      s->offset[i] = controller_->axis(i).offset();
      s->offset_rate[i] = controller_->axis(i).rate();
      s->wrench_offset[i] = fsm.bias()[i];
      s->wrench[i] = out.corrected_wrench[i];
      s->admitted_wrench[i] = out.admitted_wrench[i];
    }
    s->landing_progress = static_cast<double>(fsm.landingSteps()) / fsm.landingStepsRequired();
    s->calibration_progress =
        fsm.state() == control::AdmittanceState::kCalibrating
            ? static_cast<double>(fsm.calibrationSamples()) / fsm.calibrationSamplesRequired()
            : 0.0;
    s->safe_position.x = controller_->safeReference().position.x();
    s->safe_position.y = controller_->safeReference().position.y();
    s->safe_position.z = controller_->safeReference().position.z();
    s->rejected_wrench = counters_.rejected_wrench;
    s->rejected_desired = counters_.rejected_desired;
    s->rejected_odometry = counters_.rejected_odometry;
    s->stale_events = counters_.stale_events;
    status_pub_.publish(AdmittanceStatus::ConstPtr(s));
  }

  // The virtual spring of eq. 25 as a zig-zag from the desired position to the reference.
  void publishMarker(const ros::Time& stamp) {
    if (marker_pub_.getNumSubscribers() == 0 || !have_reference_) return;
    control::AdmittancePose desired;
    if (!desiredAt(stamp.toSec(), &desired)) return;
    auto m = boost::make_shared<visualization_msgs::Marker>();
    m->header.stamp = stamp;
    m->header.frame_id = world_frame_;
    m->ns = mav_ + "/virtual_spring";
    m->id = 0;
    m->type = visualization_msgs::Marker::LINE_STRIP;
    m->action = visualization_msgs::Marker::ADD;
    m->pose.orientation.w = 1.0;
    m->scale.x = 0.01;
    m->color.a = 1.0;
    switch (controller_->fsm().state()) {
      case control::AdmittanceState::kEngaged:
        m->color.g = 0.8;
        break;
      case control::AdmittanceState::kCalibrating:
        m->color.r = 0.9;
        m->color.g = 0.8;
        break;
      case control::AdmittanceState::kCollision:
        m->color.r = 1.0;
        break;
      case control::AdmittanceState::kIdle:
        m->color.r = m->color.g = m->color.b = 0.6;
        break;
    }
    const Eigen::Vector3d a = desired.position;
    const Eigen::Vector3d b = last_reference_.position;
    const Eigen::Vector3d axis = b - a;
    Eigen::Vector3d side = axis.cross(Eigen::Vector3d::UnitZ());
    if (side.norm() < 1e-6) side = Eigen::Vector3d::UnitX();
    side = 0.04 * side.normalized();
    constexpr int kCoils = 12;
    for (int i = 0; i <= 2 * kCoils; ++i) {
      const double s = static_cast<double>(i) / (2 * kCoils);
      const double wiggle = (i == 0 || i == 2 * kCoils) ? 0.0 : ((i % 2) ? 1.0 : -1.0);
      const Eigen::Vector3d p = a + s * axis + wiggle * side;
      geometry_msgs::Point gp;
      gp.x = p.x();
      gp.y = p.y();
      gp.z = p.z();
      m->points.push_back(gp);
    }
    marker_pub_.publish(visualization_msgs::Marker::ConstPtr(m));
  }

  void logTransition(control::AdmittanceTransition t) {
    using control::AdmittanceTransition;
    const control::AdmittanceFsm& fsm = controller_->fsm();
    if (t == AdmittanceTransition::kCollision) {
      const auto& s = controller_->safeReference().position;
      NODELET_ERROR(
          "AdmittanceController %s: COLLISION |F| = %.1f N > %.1f N: safe reference "
          "[%.2f %.2f %.2f] until ~reset",
          mav_.c_str(), fsm.correctedWrench().head<3>().norm(),
          parameters_.collision.force_threshold, s.x(), s.y(), s.z());
    } else if (t == AdmittanceTransition::kLanded) {
      NODELET_WARN(
          "AdmittanceController %s: landing detected (F_z > %.1f N for %.2f s): "
          "disengaged",
          mav_.c_str(), parameters_.landing.force_threshold, parameters_.landing.duration);
    } else if (t == AdmittanceTransition::kEngaged) {
      const auto& b = fsm.bias();
      NODELET_INFO("AdmittanceController %s: engaged, wrench offset [%.3f %.3f %.3f N, %.3f N m]",
                   mav_.c_str(), b[0], b[1], b[2], b[3]);
    } else {
      NODELET_INFO("AdmittanceController %s: %s -> %s", mav_.c_str(), control::toString(t),
                   control::toString(fsm.state()));
    }
  }

  void rejectWrench(const std::string& why) {
    ++counters_.rejected_wrench;
    NODELET_WARN_THROTTLE(kThrottle, "AdmittanceController %s: %s (%u so far)", mav_.c_str(),
                          why.c_str(), counters_.rejected_wrench);
  }
  void rejectDesired(const std::string& why) {
    ++counters_.rejected_desired;
    NODELET_WARN_THROTTLE(kThrottle, "AdmittanceController %s: %s (%u so far)", mav_.c_str(),
                          why.c_str(), counters_.rejected_desired);
  }
  void rejectOdometry(const std::string& why) {
    ++counters_.rejected_odometry;
    NODELET_WARN_THROTTLE(kThrottle, "AdmittanceController %s: %s (%u so far)", mav_.c_str(),
                          why.c_str(), counters_.rejected_odometry);
  }

  // ---- services -------------------------------------------------------------------------------

  bool answer(const control::AdmittanceCommandResult& r, const char* what,
              std_srvs::Trigger::Response& res) {
    res.success = r.success;
    res.message = r.message;
    NODELET_INFO("AdmittanceController %s: ~%s: %s (%s)", mav_.c_str(), what, r.message,
                 control::toString(controller_->fsm().state()));
    publishStatus(ros::Time::now());
    return true;
  }
  bool onEngage(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(controller_->engage(), "engage", res);
  }
  bool onDisengage(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(controller_->disengage(), "disengage", res);
  }
  bool onRecalibrate(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(controller_->recalibrate(), "recalibrate", res);
  }
  bool onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    control::AdmittancePose desired = last_reference_;
    desiredAt(ros::Time::now().toSec(), &desired);
    return answer(controller_->reset(desired), "reset", res);
  }

  // ---- diagnostics ----------------------------------------------------------------------------

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    if (!config_error_.empty()) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                   "configuration refused: " + config_error_);
      return;
    }
    const control::AdmittanceState state = controller_->fsm().state();
    if (state == control::AdmittanceState::kCollision) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "collision: safe reference");
    } else if (stale_) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                   "external_wrench stale: reference frozen");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK, control::toString(state));
    }
    stat.add("state", control::toString(state));
    stat.add("last transition", control::toString(controller_->fsm().lastTransition()));
    stat.add("rejected wrench", counters_.rejected_wrench);
    stat.add("rejected desired", counters_.rejected_desired);
    stat.add("rejected odometry", counters_.rejected_odometry);
    stat.add("stale events", counters_.stale_events);
    stat.add("clock resets", counters_.clock_resets);
  }

  std::mutex mutex_;
  control::AdmittanceParameters parameters_;
  std::unique_ptr<Controller> controller_;
  std::string config_error_;
  std::string world_frame_;
  std::string mav_;
  double period_ = 0.01;

  control::AdmittancePose desired_pose_;
  bool have_desired_pose_ = false;
  control::AdmittanceDesiredTrajectory trajectory_;
  bool use_trajectory_ = false;
  control::AdmittanceVehicleState vehicle_;
  double odometry_stamp_ = 0.0;

  bool have_wrench_ = false;
  bool have_wrench_stamp_ = false;
  double last_wrench_stamp_ = 0.0;
  double pending_time_ = 0.0;
  ros::Time last_wrench_arrival_;
  bool stale_ = false;
  control::AdmittancePose last_reference_;
  bool have_reference_ = false;
  int marker_tick_ = 0;
  Counters counters_;

  ros::Publisher reference_pub_, status_pub_, marker_pub_;
  ros::Subscriber wrench_sub_, pose_sub_, trajectory_sub_, odometry_sub_;
  std::vector<ros::ServiceServer> services_;
  ros::Timer watchdog_;
  ros::WallTimer diagnostics_timer_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::AdmittanceControllerNodelet, nodelet::Nodelet)
