// ForceEstimator: thin ROS wrapper of estimation::UsqueForceEstimator (paper IV) and its
// EstimatorMonitor. odometry + rotor_speeds -> external_wrench (world force, torque.z about z_B),
// external_wrench_covariance, estimated_odometry, force_estimator_status, diagnostics (rviz:
// VehicleMarkers). Converts, publishes ConstPtrs (zero-copy in one manager), logs and reports.
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_msgs/UInt64.h>
#include <tf2_eigen/tf2_eigen.h>

#include <boost/make_shared.hpp>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>

#include "force_estimator_status_message.h"
#include "force_estimator_step.h"
#include "passive_force_control/ForceEstimatorStatus.h"
#include "passive_force_control/RotorSpeeds.h"
#include "passive_force_control/WrenchCovarianceStamped.h"
#include "passive_force_control/estimation/estimator_monitor.h"
#include "passive_force_control/estimation/hover_offset_calibration.h"
#include "passive_force_control/estimation/usque_force_estimator.h"
#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/nodelet_support/odometry_conversion.h"
#include "passive_force_control/nodelet_support/shared_callback_queue.h"

namespace passive_force_control {

namespace {
constexpr double kThrottle = 2.0;              // s between repeats of one kind of log line
constexpr std::size_t kDebugKeepAlive = 2000;  // wrench messages held for the zero-copy proof
}  // namespace

class ForceEstimatorNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::lock_guard<std::mutex> lock(mutex_);  // no callback before the estimator exists
    mav_ = nodelet_support::resolveMavName(nh, pnh);
    world_frame_ = nodelet_support::resolveWorldFrame(pnh);
    pnh.param<std::string>("body_frame", body_frame_, mav_ + "/base_link");
    std::string error, describe, vehicle_config;
    try {
      if (!pnh.hasParam("config_files") && !pnh.hasParam("config_file")) {
        throw ParameterError("~config_file", "private parameter (force_estimator.yaml) missing");
      }
      if (!pnh.getParam("vehicle_config", vehicle_config)) {
        throw ParameterError("~vehicle_config", "private parameter (firefly.yaml) missing");
      }
      const auto vehicle = model::FireflyParameters::fromYamlFile(vehicle_config);
      const LayeredConfig config = nodelet_support::loadComponentConfig(pnh);
      describe = config.describe();
      const auto params = estimation::ForceEstimatorParameters::fromYaml(config.reader());
      settings_ = estimation::EstimatorOutputSettings::fromYaml(config.reader());
      pnh.getParam("publish_invalid_wrench", settings_.publish_invalid_wrench);
      pnh.getParam("publish_debug_addresses", publish_debug_addresses_);
      settings_.validate("~");
      estimator_ = std::make_unique<estimation::UsqueForceEstimator>(vehicle, params);
      calibration_ = std::make_unique<estimation::HoverOffsetCalibration>(
          estimation::HoverOffsetCalibrationParameters::fromYaml(config.reader()));
    } catch (const ParameterError& e) {
      error = e.what();
    }
    diagnostics_ = nodelet_support::makeDiagnostics(
        nh, pnh, getName(), this, &ForceEstimatorNodelet::diagnose, &mutex_, mav_,
        "force estimator " + mav_, settings_.diagnostics_period);
    if (!error.empty()) {
      // Refused at load: nothing is subscribed or advertised, the diagnostics say why.
      NODELET_ERROR("ForceEstimator %s: configuration refused: %s", mav_.c_str(), error.c_str());
      diagnostics_->refuse(error);
      return;
    }
    monitor_ = std::make_unique<estimation::EstimatorMonitor>(settings_.expected_odometry_rate,
                                                              ros::WallTime::now().toSec());
    step_ =
        std::make_unique<ForceEstimatorStep>(estimator_.get(), monitor_.get(), calibration_.get(),
                                             settings_.publish_invalid_wrench, world_frame_);
    wrench_pub_ = nh.advertise<geometry_msgs::WrenchStamped>("external_wrench", 10);
    covariance_pub_ = nh.advertise<WrenchCovarianceStamped>("external_wrench_covariance", 10);
    odometry_pub_ = nh.advertise<nav_msgs::Odometry>("estimated_odometry", 10);
    status_pub_ = nh.advertise<ForceEstimatorStatus>("force_estimator_status", 10);
    if (publish_debug_addresses_) {
      address_pub_ = pnh.advertise<std_msgs::UInt64>("debug/external_wrench_address", 100);
    }
    // Queues of 1 s at 100 Hz: a stalled manager catches up on stamps instead of dropping input.
    const auto hints = ros::TransportHints().tcpNoDelay();
    // The inputs on the chain's shared queue if the launch names one (else the manager's).
    ros::NodeHandle chain = nodelet_support::chainNodeHandle(nh, &chain_queue_);
    rotor_sub_ =
        chain.subscribe("rotor_speeds", 100, &ForceEstimatorNodelet::onRotorSpeeds, this, hints);
    odometry_sub_ =
        chain.subscribe("odometry", 100, &ForceEstimatorNodelet::onOdometry, this, hints);
    NODELET_DEBUG("ForceEstimator %s: %s (vehicle %s), force model %s", mav_.c_str(),
                  describe.c_str(), vehicle_config.c_str(),
                  estimator_->parameters().force_model == estimation::ForceModel::kRandomWalk
                      ? "random walk (eq. 12)"
                      : "exponential decay (eq. 13)");
    if (calibration_->phase() != estimation::HoverOffsetCalibration::Phase::kOff) {
      NODELET_DEBUG("ForceEstimator %s: hover offset calibration on (no admittance FSM removes it)",
                    mav_.c_str());
    }
  }

  void onRotorSpeeds(const RotorSpeeds::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto verdict = step_->onRotorSpeeds(*msg);
    if (verdict != estimation::InputVerdict::kAccepted) {
      NODELET_WARN_THROTTLE(kThrottle, "ForceEstimator %s: rotor_speeds rejected (%s, %zu values)",
                            mav_.c_str(), estimation::toString(verdict),
                            msg->angular_velocities.size());
    }
  }

  void onOdometry(const nav_msgs::Odometry::ConstPtr& msg) {
    std::lock_guard<std::mutex> lock(mutex_);
    const double t = msg->header.stamp.toSec();
    // A fresh message per publish: a zero-copy subscriber may still hold the previous one.
    auto wrench = boost::make_shared<geometry_msgs::WrenchStamped>();
    const EstimatorOdometryOutcome out = step_->onOdometry(*msg, wrench.get());
    logRepairs(out.repairs, t);
    if (out.rejected) {
      NODELET_WARN_THROTTLE(kThrottle, "ForceEstimator %s: odometry rejected (%s, stamp %.6f)",
                            mav_.c_str(), out.rejected, t);
      return publishStepStatus(msg->header.stamp);
    }
    if (!estimator_->initialized()) {
      NODELET_WARN_THROTTLE(kThrottle, "ForceEstimator %s: odometry without rotor_speeds yet",
                            mav_.c_str());
      return publishStepStatus(msg->header.stamp);
    }
    if (!out.fused) return publishStepStatus(msg->header.stamp);
    if (out.now != out.before && out.now == estimation::EstimateValidity::kValid) {
      NODELET_INFO("ForceEstimator %s: estimate valid", mav_.c_str());
    } else if (out.now != out.before) {
      NODELET_WARN_THROTTLE(kThrottle, "ForceEstimator %s: estimate %s", mav_.c_str(),
                            estimation::toString(out.now));
    }
    if (out.calibrated) {
      const Eigen::Vector4d& o = calibration_->offset();
      NODELET_INFO(
          "ForceEstimator %s: hover offset calibrated: F [%.3f %.3f %.3f] N, tau_z %.4f "
          "N m, subtracted from now on",
          mav_.c_str(), o[0], o[1], o[2], o[3]);
    }
    if (out.wrench) publishWrench(wrench);
    publishDebug(msg->header.stamp);
  }

  // An odometry message that was not fused still ends its step with a status (stamp = its
  // stamp, no wrench): the chain lockstep counts one status per odometry (docs/bridge.md).
  void publishStepStatus(const ros::Time& stamp) {
    if (stamp.isZero()) return;
    status_pub_.publish(ForceEstimatorStatus::ConstPtr(makeStatus(stamp)));
  }

  // What the core repaired on this message (it counts; the wrapper tells the operator).
  void logRepairs(const estimation::EstimatorRepairs& r, double t) {
    const estimation::EstimatorCounters& c = estimator_->counters();
    if (r.cholesky_failure || r.innovation_failure) {
      NODELET_ERROR_THROTTLE(kThrottle,
                             "ForceEstimator %s: %s at %.6f: covariance reset (%lu Cholesky, %lu "
                             "innovation failures so far)",
                             mav_.c_str(),
                             r.cholesky_failure ? "Cholesky of P failed"
                                                : "innovation covariance not positive definite",
                             t, static_cast<unsigned long>(c.cholesky_failures),
                             static_cast<unsigned long>(c.innovation_failures));
    }
    if (r.clock_reset || r.gap_reset) {
      NODELET_WARN_THROTTLE(
          kThrottle,
          "ForceEstimator %s: %s before %.6f: filter restarted from the "
          "measurement (%lu clock, %lu gap resets so far)",
          mav_.c_str(), r.clock_reset ? "stamps jumped back" : "odometry gap over max_gap", t,
          static_cast<unsigned long>(c.clock_resets), static_cast<unsigned long>(c.gap_resets));
    }
  }

  void publishDebug(const ros::Time& stamp) {
    // The debug and visualisation outputs are built only for a listener (an inter-process
    // subscriber is counted too): on the vehicle nobody listens and they cost nothing.
    if (covariance_pub_.getNumSubscribers() > 0) publishCovariance(stamp);
    if (odometry_pub_.getNumSubscribers() > 0) publishOdometry(estimator_->bodyState(), stamp);
    if (status_pub_.getNumSubscribers() > 0) {
      status_pub_.publish(ForceEstimatorStatus::ConstPtr(makeStatus(stamp)));
    }
  }

  void publishCovariance(const ros::Time& stamp) {
    auto covariance = boost::make_shared<WrenchCovarianceStamped>();
    covariance->header.stamp = stamp;
    covariance->header.frame_id = world_frame_;
    Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(covariance->covariance.data()) =
        estimator_->wrenchCovariance();
    covariance_pub_.publish(WrenchCovarianceStamped::ConstPtr(covariance));
  }

  void publishOdometry(const model::RigidBodyState& s, const ros::Time& stamp) {
    auto odometry = boost::make_shared<nav_msgs::Odometry>();
    const Eigen::Vector3d v_body = s.orientation.toRotationMatrix().transpose() * s.velocity;
    const nodelet_support::OdometryState out{0.0,    s.position,         s.orientation, s.velocity,
                                             v_body, s.angular_velocity, s.orientation};
    nodelet_support::toOdometryMsg(out, stamp, world_frame_, body_frame_, odometry.get());
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> pose_cov, twist_cov;
    estimation::odometryCovariances(*estimator_, &pose_cov, &twist_cov);
    Eigen::Map<decltype(pose_cov)>(odometry->pose.covariance.data()) = pose_cov;
    Eigen::Map<decltype(twist_cov)>(odometry->twist.covariance.data()) = twist_cov;
    odometry_pub_.publish(nav_msgs::Odometry::ConstPtr(odometry));
  }

  void publishWrench(const geometry_msgs::WrenchStamped::ConstPtr& out) {
    wrench_pub_.publish(out);
    if (!publish_debug_addresses_) return;
    // Zero-copy proof (test only): the published object is kept alive, so no other object can
    // take its address; a subscriber holding a pointer with this address holds it.
    debug_keep_alive_.push_back(out);
    if (debug_keep_alive_.size() > kDebugKeepAlive) debug_keep_alive_.pop_front();
    auto address = boost::make_shared<std_msgs::UInt64>();
    address->data = reinterpret_cast<std::uintptr_t>(out.get());
    address_pub_.publish(std_msgs::UInt64::ConstPtr(address));
  }

  boost::shared_ptr<ForceEstimatorStatus> makeStatus(const ros::Time& stamp) const {
    auto st = boost::make_shared<ForceEstimatorStatus>();
    st->header.stamp = stamp;
    st->header.frame_id = world_frame_;
    fillForceEstimatorStatus(*estimator_, monitor_->totals(estimator_->counters()), *calibration_,
                             st.get());
    return st;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    const estimation::EstimateValidity validity = estimator_->validity();
    const estimation::EstimatorHealth h =
        monitor_->assess(ros::WallTime::now().toSec(), validity, estimator_->counters());
    const estimation::EstimatorCounters c = monitor_->totals(estimator_->counters());
    stat.summary(static_cast<std::uint8_t>(h.level), h.summary);
    stat.add("validity", estimation::toString(validity));
    stat.add("offset calibration", estimation::toString(calibration_->phase()));
    stat.add("odometry rate [Hz]", h.odometry_rate);
    stat.add("rotor_speeds rate [Hz]", h.rotor_rate);
    for (const auto& counter : estimation::namedCounters(c)) stat.add(counter.name, counter.value);
    if (!estimator_->initialized()) return;
    stat.add("force std max [N]", estimation::wrenchStd(*estimator_).x());
    stat.add("torque std [N m]", estimation::wrenchStd(*estimator_).y());
  }

  std::mutex mutex_;
  std::shared_ptr<nodelet_support::SharedCallbackQueue> chain_queue_;  // outlives the subscribers
  std::unique_ptr<estimation::UsqueForceEstimator> estimator_;
  std::unique_ptr<estimation::EstimatorMonitor> monitor_;
  std::unique_ptr<estimation::HoverOffsetCalibration> calibration_;
  std::unique_ptr<ForceEstimatorStep> step_;  // the per-message work (conversion + core step)
  std::unique_ptr<nodelet_support::ComponentDiagnostics> diagnostics_;
  estimation::EstimatorOutputSettings settings_;
  std::string mav_, world_frame_, body_frame_;
  bool publish_debug_addresses_ = false;
  std::deque<geometry_msgs::WrenchStamped::ConstPtr> debug_keep_alive_;
  ros::Publisher wrench_pub_, covariance_pub_, odometry_pub_, status_pub_, address_pub_;
  ros::Subscriber rotor_sub_, odometry_sub_;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::ForceEstimatorNodelet, nodelet::Nodelet)
