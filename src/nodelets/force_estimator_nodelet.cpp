// ForceEstimator: thin ROS wrapper of estimation::UsqueForceEstimator (paper IV).
// odometry (nav_msgs/Odometry, twist in the child = body frame) + rotor_speeds -> external_wrench
// (WrenchStamped, world force, torque.z about z_B), external_wrench_covariance, estimated_odometry,
// external_wrench_marker, force_estimator_status, diagnostics. All checks and all math are in
// the core; this file converts messages, publishes ConstPtrs (zero-copy in one manager), logs
// (throttled) and reports.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/UInt64.h>
#include <visualization_msgs/Marker.h>

#include <boost/make_shared.hpp>
#include <cmath>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>

#include "passive_force_control/ForceEstimatorStatus.h"
#include "passive_force_control/RotorSpeeds.h"
#include "passive_force_control/WrenchCovarianceStamped.h"
#include "passive_force_control/estimation/usque_force_estimator.h"
#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;              // s between repeats of one kind of log line
constexpr std::size_t kDebugKeepAlive = 2000;  // wrench messages held for the zero-copy proof
}  // namespace

class ForceEstimatorNodelet : public nodelet::Nodelet {
 private:
  using Estimator = estimation::UsqueForceEstimator;

  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string ns = nh.getNamespace();
    if (!pnh.getParam("mav_name", mav_) && !nh.getParam("mav_name", mav_)) {
      mav_ = ns.substr(ns.find_last_of('/') + 1);
    }
    pnh.param<std::string>("world_frame", world_frame_, "world");
    pnh.param<std::string>("body_frame", body_frame_, mav_ + "/base_link");

    updater_ = std::make_unique<diagnostic_updater::Updater>(nh, pnh, getName());
    updater_->setHardwareID(mav_);
    updater_->add("force estimator " + mav_, this, &ForceEstimatorNodelet::diagnose);

    std::string config_file, vehicle_config;
    try {
      if (!pnh.getParam("config_file", config_file)) {
        throw ParameterError("~config_file", "private parameter (force_estimator.yaml) missing");
      }
      if (!pnh.getParam("vehicle_config", vehicle_config)) {
        throw ParameterError("~vehicle_config", "private parameter (firefly.yaml) missing");
      }
      const auto vehicle = model::FireflyParameters::fromYamlFile(vehicle_config);
      const auto params = estimation::ForceEstimatorParameters::fromYamlFile(config_file);
      readPublishing(ParameterReader::fromFile(config_file), pnh);
      estimator_ = std::make_unique<Estimator>(vehicle, params);
    } catch (const ParameterError& e) {
      config_error_ = e.what();
    }
    const double period = diagnostics_period_ > 0.0 ? diagnostics_period_ : 1.0;
    diagnostics_timer_ = nh.createWallTimer(ros::WallDuration(period), [this](const auto&) {
      std::lock_guard<std::mutex> lock(mutex_);
      updater_->force_update();
    });
    if (!config_error_.empty()) {
      // Refused at load: nothing is subscribed or advertised, the diagnostics say why.
      NODELET_FATAL("ForceEstimator %s: configuration refused: %s", mav_.c_str(),
                    config_error_.c_str());
      updater_->force_update();
      return;
    }

    wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("external_wrench", 10);
    covariance_pub_ = nh.advertise<WrenchCovarianceStamped>("external_wrench_covariance", 10);
    odometry_pub_ = nh.advertise<nav_msgs::Odometry>("estimated_odometry", 10);
    marker_pub_ = nh.advertise<visualization_msgs::Marker>("external_wrench_marker", 2);
    status_pub_ = nh.advertise<ForceEstimatorStatus>("force_estimator_status", 10);
    if (publish_debug_addresses_) {
      address_pub_ = pnh.advertise<std_msgs::UInt64>("debug/external_wrench_address", 100);
    }
    // Queues of 1 s at 100 Hz: a stalled manager catches up on stamps instead of dropping input.
    const auto hints = ros::TransportHints().tcpNoDelay();
    rotor_sub_ =
        nh.subscribe("rotor_speeds", 100, &ForceEstimatorNodelet::onRotorSpeeds, this, hints);
    odometry_sub_ = nh.subscribe("odometry", 100, &ForceEstimatorNodelet::onOdometry, this, hints);
    last_rate_time_ = ros::WallTime::now();
    NODELET_INFO("ForceEstimator %s: %s (vehicle %s), force model %s, marker %.3f m/N",
                 mav_.c_str(), config_file.c_str(), vehicle_config.c_str(),
                 estimator_->parameters().force_model == estimation::ForceModel::kRandomWalk
                     ? "random walk (eq. 12)"
                     : "exponential decay (eq. 13)",
                 marker_scale_);
  }

  // ROS-side settings from the YAML's `publishing:` section; private ROS params override.
  void readPublishing(const ParameterReader& root, ros::NodeHandle& pnh) {
    if (root.has("publishing")) {
      const ParameterReader r = root.child("publishing");
      marker_scale_ = r.positive("marker_scale", marker_scale_);
      diagnostics_period_ = r.positive("diagnostics_period", diagnostics_period_);
      expected_rate_ = r.positive("expected_odometry_rate", expected_rate_);
      publish_invalid_wrench_ = r.boolean("publish_invalid_wrench", publish_invalid_wrench_);
    }
    pnh.getParam("marker_scale", marker_scale_);
    pnh.getParam("publish_invalid_wrench", publish_invalid_wrench_);
    pnh.getParam("publish_debug_addresses", publish_debug_addresses_);
    if (!(marker_scale_ > 0.0) || !std::isfinite(marker_scale_)) {
      throw ParameterError("~marker_scale", "must be > 0 and finite");
    }
  }

  // ---- inputs ---------------------------------------------------------------------------------

  void onRotorSpeeds(const RotorSpeeds::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++rotor_messages_;
    const auto& n = msg->angular_velocities;
    const auto verdict = estimator_->addRotorSpeeds(msg->header.stamp.toSec(), n.data(), n.size());
    if (verdict != estimation::InputVerdict::kAccepted) {
      NODELET_WARN_THROTTLE(kThrottle, "ForceEstimator %s: rotor_speeds rejected (%s, %zu values)",
                            mav_.c_str(), estimation::toString(verdict), n.size());
    }
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++odometry_messages_;
    const auto& pose = msg->pose.pose;
    const auto& twist = msg->twist.twist;
    const Eigen::Vector3d position(pose.position.x, pose.position.y, pose.position.z);
    const Eigen::Quaterniond q(pose.orientation.w, pose.orientation.x, pose.orientation.y,
                               pose.orientation.z);
    const Eigen::Vector3d linear(twist.linear.x, twist.linear.y, twist.linear.z);
    const Eigen::Vector3d angular(twist.angular.x, twist.angular.y, twist.angular.z);
    const double t = msg->header.stamp.toSec();
    // nav_msgs convention: twist in child_frame_id (the body). A driver that states the world
    // frame as child frame sends a world twist.
    const bool world_twist = !msg->child_frame_id.empty() && msg->child_frame_id == world_frame_;
    const estimation::OdometryMeasurement m =
        world_twist ? estimation::measurementFromWorldTwist(t, position, q, linear, angular)
                    : estimation::measurementFromBodyTwist(t, position, q, linear, angular);
    const estimation::EstimateValidity before = estimator_->validity();
    const estimation::EstimatorCounters counted = estimator_->counters();
    const auto verdict = estimator_->addOdometry(m);
    logRepairs(counted, estimator_->counters(), t);
    if (verdict != estimation::InputVerdict::kAccepted) {
      NODELET_WARN_THROTTLE(kThrottle, "ForceEstimator %s: odometry rejected (%s, stamp %.6f)",
                            mav_.c_str(), estimation::toString(verdict), t);
      return;
    }
    if (!estimator_->initialized()) {
      NODELET_WARN_THROTTLE(kThrottle, "ForceEstimator %s: odometry without rotor_speeds yet",
                            mav_.c_str());
      return;
    }
    if (estimator_->time() != t) return;  // not fused
    const estimation::EstimateValidity now = estimator_->validity();
    if (now != before) {
      if (now == estimation::EstimateValidity::kValid) {
        NODELET_INFO("ForceEstimator %s: estimate valid", mav_.c_str());
      } else {
        NODELET_WARN_THROTTLE(kThrottle, "ForceEstimator %s: estimate %s", mav_.c_str(),
                              estimation::toString(now));
      }
    }
    publish(msg->header.stamp);
  }

  // What the core repaired on this message (it counts; the wrapper tells the operator).
  void logRepairs(const estimation::EstimatorCounters& before,
                  const estimation::EstimatorCounters& after, double t) {
    if (after.cholesky_failures > before.cholesky_failures) {
      NODELET_ERROR_THROTTLE(kThrottle,
                             "ForceEstimator %s: Cholesky of P failed at %.6f: covariance reset "
                             "to P0 (%lu so far)",
                             mav_.c_str(), t, static_cast<unsigned long>(after.cholesky_failures));
    }
    if (after.innovation_failures > before.innovation_failures) {
      NODELET_ERROR_THROTTLE(kThrottle,
                             "ForceEstimator %s: innovation covariance not positive definite at "
                             "%.6f: update skipped, covariance reset",
                             mav_.c_str(), t);
    }
    if (after.clock_resets > before.clock_resets) {
      NODELET_WARN_THROTTLE(kThrottle,
                            "ForceEstimator %s: stamps jumped back to %.6f: clock restart, filter "
                            "restarted",
                            mav_.c_str(), t);
    }
    if (after.gap_resets > before.gap_resets) {
      NODELET_WARN_THROTTLE(kThrottle,
                            "ForceEstimator %s: odometry gap over %.3f s before %.6f: restarted "
                            "from the measurement (%lu so far)",
                            mav_.c_str(), estimator_->parameters().max_gap, t,
                            static_cast<unsigned long>(after.gap_resets));
    }
  }

  // ---- outputs --------------------------------------------------------------------------------

  void publish(const ros::Time& stamp) {
    const model::RigidBodyState& s = estimator_->bodyState();
    const model::ExternalWrench& w = estimator_->wrench();
    const bool valid = estimator_->valid();

    if (valid || publish_invalid_wrench_) {
      auto wrench = boost::make_shared<geometry_msgs::WrenchStamped>();
      wrench->header.stamp = stamp;
      wrench->header.frame_id = world_frame_;
      wrench->wrench.force.x = w.force.x();
      wrench->wrench.force.y = w.force.y();
      wrench->wrench.force.z = w.force.z();
      wrench->wrench.torque.z = w.yaw_torque;  // about z_B; x, y stay 0 (paper IV)
      const geometry_msgs::WrenchStamped::ConstPtr out = wrench;
      wrench_pub_.publish(out);
      if (publish_debug_addresses_) {
        // Zero-copy proof (test only): the published object is kept alive, so no other object
        // can take its address; a subscriber holding a pointer with this address holds it.
        debug_keep_alive_.push_back(out);
        if (debug_keep_alive_.size() > kDebugKeepAlive) debug_keep_alive_.pop_front();
        auto address = boost::make_shared<std_msgs::UInt64>();
        address->data = reinterpret_cast<std::uintptr_t>(out.get());
        address_pub_.publish(std_msgs::UInt64::ConstPtr(address));
      }
    }

    auto covariance = boost::make_shared<WrenchCovarianceStamped>();
    covariance->header.stamp = stamp;
    covariance->header.frame_id = world_frame_;
    const Estimator::WrenchCovariance c = estimator_->wrenchCovariance();
    for (int r = 0; r < 4; ++r) {
      for (int k = 0; k < 4; ++k) covariance->covariance[4 * r + k] = c(r, k);
    }
    covariance_pub_.publish(WrenchCovarianceStamped::ConstPtr(covariance));

    auto odometry = boost::make_shared<nav_msgs::Odometry>();
    odometry->header.stamp = stamp;
    odometry->header.frame_id = world_frame_;
    odometry->child_frame_id = body_frame_;
    odometry->pose.pose.position.x = s.position.x();
    odometry->pose.pose.position.y = s.position.y();
    odometry->pose.pose.position.z = s.position.z();
    odometry->pose.pose.orientation.w = s.orientation.w();
    odometry->pose.pose.orientation.x = s.orientation.x();
    odometry->pose.pose.orientation.y = s.orientation.y();
    odometry->pose.pose.orientation.z = s.orientation.z();
    const Eigen::Matrix3d r_wb = s.orientation.toRotationMatrix();
    const Eigen::Vector3d v_body = r_wb.transpose() * s.velocity;  // nav_msgs: body twist
    odometry->twist.twist.linear.x = v_body.x();
    odometry->twist.twist.linear.y = v_body.y();
    odometry->twist.twist.linear.z = v_body.z();
    odometry->twist.twist.angular.x = s.angular_velocity.x();
    odometry->twist.twist.angular.y = s.angular_velocity.y();
    odometry->twist.twist.angular.z = s.angular_velocity.z();
    const Estimator::Covariance& p = estimator_->covariance();
    Eigen::Matrix<double, 6, 6> pose_cov, twist_cov;
    pose_cov << p.block<3, 3>(Estimator::kPosition, Estimator::kPosition),
        p.block<3, 3>(Estimator::kPosition, Estimator::kAttitude),
        p.block<3, 3>(Estimator::kAttitude, Estimator::kPosition),
        p.block<3, 3>(Estimator::kAttitude, Estimator::kAttitude);
    twist_cov.setZero();
    twist_cov.topLeftCorner<3, 3>() =
        r_wb.transpose() * p.block<3, 3>(Estimator::kVelocity, Estimator::kVelocity) * r_wb;
    twist_cov.bottomRightCorner<3, 3>() =
        p.block<3, 3>(Estimator::kAngularVelocity, Estimator::kAngularVelocity);
    for (int r = 0; r < 6; ++r) {
      for (int k = 0; k < 6; ++k) {
        odometry->pose.covariance[6 * r + k] = pose_cov(r, k);
        odometry->twist.covariance[6 * r + k] = twist_cov(r, k);
      }
    }
    odometry_pub_.publish(nav_msgs::Odometry::ConstPtr(odometry));

    auto marker = boost::make_shared<visualization_msgs::Marker>();
    marker->header.stamp = stamp;
    marker->header.frame_id = world_frame_;
    marker->ns = mav_ + "/external_force";
    marker->id = 0;
    marker->type = visualization_msgs::Marker::ARROW;
    marker->action = visualization_msgs::Marker::ADD;
    marker->pose.orientation.w = 1.0;
    geometry_msgs::Point from, to;
    from.x = s.position.x();
    from.y = s.position.y();
    from.z = s.position.z();
    to.x = from.x + marker_scale_ * w.force.x();
    to.y = from.y + marker_scale_ * w.force.y();
    to.z = from.z + marker_scale_ * w.force.z();
    marker->points = {from, to};
    marker->scale.x = 0.02;  // shaft diameter
    marker->scale.y = 0.05;  // head diameter
    marker->scale.z = 0.05;  // head length
    marker->color.a = 1.0;
    marker->color.r = valid ? 0.1f : 1.0f;
    marker->color.g = valid ? 0.8f : 0.2f;
    marker->color.b = 0.1f;
    marker->lifetime = ros::Duration(0.5);
    marker_pub_.publish(visualization_msgs::Marker::ConstPtr(marker));

    status_pub_.publish(ForceEstimatorStatus::ConstPtr(makeStatus(stamp)));
  }

  boost::shared_ptr<ForceEstimatorStatus> makeStatus(const ros::Time& stamp) const {
    auto st = boost::make_shared<ForceEstimatorStatus>();
    const estimation::EstimatorCounters& c = estimator_->counters();
    st->header.stamp = stamp;
    st->header.frame_id = world_frame_;
    st->validity = static_cast<std::uint8_t>(estimator_->validity());
    st->valid = estimator_->valid();
    const Estimator::WrenchCovariance wc = estimator_->wrenchCovariance();
    st->force_std_max = std::sqrt(wc.diagonal().head<3>().maxCoeff());
    st->torque_std = std::sqrt(wc(3, 3));
    st->odometry_accepted = c.odometry_accepted;
    st->odometry_rejected =
        c.odometry_non_finite + c.odometry_quaternion_rejected + c.odometry_stamp_rejected;
    st->rotor_speeds_accepted = c.rotor_accepted;
    st->rotor_speeds_rejected =
        c.rotor_non_finite + c.rotor_wrong_size + c.rotor_out_of_range + c.rotor_stamp_rejected;
    st->clock_resets = c.clock_resets;
    st->gap_resets = c.gap_resets;
    st->stale_rotor_steps = c.stale_rotor_steps;
    st->cholesky_failures = c.cholesky_failures;
    return st;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    if (!config_error_.empty()) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "configuration refused");
      stat.add("error", config_error_);
      return;
    }
    const ros::WallTime now = ros::WallTime::now();
    const double elapsed = (now - last_rate_time_).toSec();
    const double odometry_rate = elapsed > 0.0 ? odometry_messages_ / elapsed : 0.0;
    const double rotor_rate = elapsed > 0.0 ? rotor_messages_ / elapsed : 0.0;
    odometry_messages_ = rotor_messages_ = 0;
    last_rate_time_ = now;

    const estimation::EstimateValidity validity = estimator_->validity();
    const estimation::EstimatorCounters& c = estimator_->counters();
    const std::uint64_t rejected =
        c.odometry_non_finite + c.odometry_quaternion_rejected + c.odometry_stamp_rejected +
        c.rotor_non_finite + c.rotor_wrong_size + c.rotor_out_of_range + c.rotor_stamp_rejected;
    if (validity == estimation::EstimateValidity::kValid) {
      if (odometry_rate < 0.5 * expected_rate_) {
        stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "odometry rate low");
      } else if (rejected > reported_rejected_) {
        stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "valid, rejected input");
      } else {
        stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "valid");
      }
    } else if (validity == estimation::EstimateValidity::kUninitialized) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no estimate");
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, estimation::toString(validity));
    }
    reported_rejected_ = rejected;
    stat.add("validity", estimation::toString(validity));
    stat.add("odometry rate [Hz]", odometry_rate);
    stat.add("rotor_speeds rate [Hz]", rotor_rate);
    stat.add("odometry accepted", c.odometry_accepted);
    stat.add("odometry rejected: NaN/Inf", c.odometry_non_finite);
    stat.add("odometry rejected: quaternion not unit", c.odometry_quaternion_rejected);
    stat.add("odometry normalized quaternion", c.odometry_quaternion_normalized);
    stat.add("odometry rejected: stamp", c.odometry_stamp_rejected);
    stat.add("odometry before rotor speeds", c.odometry_without_rotor_speeds);
    stat.add("rotor_speeds accepted", c.rotor_accepted);
    stat.add("rotor_speeds rejected: NaN/Inf", c.rotor_non_finite);
    stat.add("rotor_speeds rejected: size", c.rotor_wrong_size);
    stat.add("rotor_speeds rejected: range", c.rotor_out_of_range);
    stat.add("rotor_speeds rejected: stamp", c.rotor_stamp_rejected);
    stat.add("clock resets", c.clock_resets);
    stat.add("gap resets", c.gap_resets);
    stat.add("stale rotor speed steps", c.stale_rotor_steps);
    stat.add("cholesky failures", c.cholesky_failures);
    stat.add("innovation failures", c.innovation_failures);
    if (estimator_->initialized()) {
      const Estimator::WrenchCovariance wc = estimator_->wrenchCovariance();
      stat.add("force std max [N]", std::sqrt(wc.diagonal().head<3>().maxCoeff()));
      stat.add("torque std [N m]", std::sqrt(wc(3, 3)));
    }
  }

  std::mutex mutex_;
  std::unique_ptr<Estimator> estimator_;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::string mav_, world_frame_, body_frame_, config_error_;
  double marker_scale_ = 0.1;
  double diagnostics_period_ = 1.0;
  double expected_rate_ = 100.0;
  bool publish_invalid_wrench_ = false;
  bool publish_debug_addresses_ = false;
  std::deque<geometry_msgs::WrenchStamped::ConstPtr> debug_keep_alive_;
  ros::Publisher wrench_pub_, covariance_pub_, odometry_pub_, marker_pub_, status_pub_,
      address_pub_;
  ros::Subscriber rotor_sub_, odometry_sub_;
  ros::WallTimer diagnostics_timer_;
  ros::WallTime last_rate_time_;
  std::uint64_t odometry_messages_ = 0, rotor_messages_ = 0, reported_rejected_ = 0;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::ForceEstimatorNodelet, nodelet::Nodelet)
