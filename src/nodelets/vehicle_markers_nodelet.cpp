// VehicleMarkers: one visualization_msgs/MarkerArray per vehicle (`markers`) of what it feels
// and does, for rviz. Loaded in the vehicle's manager, so its inputs arrive in-process
// (zero-copy): odometry, external_wrench (+ _covariance, force_estimator_status), the admittance
// `status` and `reference`, `predicted_trajectory`, and the world truth
// /ground_truth/<mav>/external_wrench (sim only). Nobody listening on `markers`: no input is
// subscribed (so no publisher builds its debug outputs for it) and nothing is built. The markers
// themselves are built by nodelet_support::buildVehicleMarkers (gtested).
#include <nodelet/nodelet.h>
#include <ros/ros.h>

#include <boost/make_shared.hpp>
#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>
#include <vector>

#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/force_markers.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"

namespace passive_force_control {

class VehicleMarkersNodelet : public nodelet::Nodelet {
 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    std::lock_guard<std::mutex> lock(mutex_);
    settings_.mav = nodelet_support::resolveMavName(nh, pnh);
    settings_.world_frame = nodelet_support::resolveWorldFrame(pnh);
    // Every vehicle's at once: /pfc_rviz/force_scale and /pfc_rviz/show_covariance (e.g. set
    // by the screenshot script), overridden by the nodelet's own ~force_scale, ~show_covariance.
    double scale = settings_.force_scale;
    bool covariance = settings_.show_covariance;
    ros::param::get("/pfc_rviz/force_scale", scale);
    ros::param::get("/pfc_rviz/show_covariance", covariance);
    pnh.param("force_scale", settings_.force_scale, scale);
    pnh.param("show_covariance", settings_.show_covariance, covariance);
    pnh.param("torque_scale", settings_.torque_scale, settings_.torque_scale);
    pnh.param("torque_radius", settings_.torque_radius, settings_.torque_radius);
    pnh.param("max_arrow_length", settings_.max_arrow_length, settings_.max_arrow_length);
    pnh.param("covariance_sigma", settings_.covariance_sigma, settings_.covariance_sigma);
    pnh.param("text_height", settings_.text_height, settings_.text_height);
    pnh.param("rate", settings_.rate, settings_.rate);
    pnh.param<std::string>("truth_topic", truth_topic_,
                           "/ground_truth/" + settings_.mav + "/external_wrench");
    diagnostics_ = std::make_unique<nodelet_support::ComponentDiagnostics>(
        nh, pnh, getName(), settings_.mav, "vehicle markers " + settings_.mav,
        [this](diagnostic_updater::DiagnosticStatusWrapper& s) {
          s.summary(diagnostic_msgs::DiagnosticStatus::OK, subs_.empty() ? "idle" : "drawing");
          s.add("published", published_);
        },
        &mutex_);
    try {
      settings_.validate("~");
    } catch (const ParameterError& e) {
      NODELET_ERROR("VehicleMarkers %s: configuration refused: %s", settings_.mav.c_str(),
                    e.what());
      return diagnostics_->refuse(e.what());
    }
    marker_pub_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 2);
    // Wall time: a viewer wants 10 Hz whatever the simulation's pace.
    timer_ = nh.createWallTimer(ros::WallDuration(1.0 / settings_.rate),
                                &VehicleMarkersNodelet::onTimer, this);
    NODELET_DEBUG("VehicleMarkers %s: %.3f m/N, %.1f Hz, truth %s", settings_.mav.c_str(),
                  settings_.force_scale, settings_.rate, truth_topic_.c_str());
  }

  template <class M>
  void follow(const std::string& topic, boost::shared_ptr<const M>* slot) {
    ros::NodeHandle& nh = getNodeHandle();
    subs_.push_back(nh.subscribe<M>(
        topic, 2,
        [this, slot](const boost::shared_ptr<const M>& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          *slot = msg;
        },
        ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay()));
  }

  void onTimer(const ros::WallTimerEvent&) {
    std::vector<ros::Subscriber> dropped;  // unsubscribed outside the lock (see below)
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (marker_pub_.getNumSubscribers() == 0) {
        dropped.swap(subs_);
        inputs_ = {};
      } else {
        draw();
      }
    }
    // Shutting a subscriber down waits for its running callback, which may wait for mutex_.
    dropped.clear();
  }

  void draw() {
    if (subs_.empty()) {
      follow("odometry", &inputs_.odometry);
      follow("external_wrench", &inputs_.estimate);
      follow(truth_topic_, &inputs_.truth);
      if (settings_.show_covariance) follow("external_wrench_covariance", &inputs_.covariance);
      follow("force_estimator_status", &inputs_.estimator_status);
      follow("status", &inputs_.admittance_status);
      follow("reference", &inputs_.reference);
      follow("predicted_trajectory", &inputs_.prediction);
    }
    auto markers = boost::make_shared<visualization_msgs::MarkerArray>();
    nodelet_support::buildVehicleMarkers(inputs_, settings_, markers.get());
    marker_pub_.publish(visualization_msgs::MarkerArray::ConstPtr(markers));
    ++published_;
  }

  std::mutex mutex_;
  nodelet_support::VehicleMarkerSettings settings_;
  nodelet_support::VehicleMarkerInputs inputs_;
  std::string truth_topic_;
  unsigned long published_ = 0;
  ros::Publisher marker_pub_;
  std::vector<ros::Subscriber> subs_;
  ros::WallTimer timer_;
  std::unique_ptr<nodelet_support::ComponentDiagnostics> diagnostics_;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::VehicleMarkersNodelet, nodelet::Nodelet)
