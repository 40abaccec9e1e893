// FlightRecorder: thin nodelet around recorder::BagRecorder. Loaded into a vehicle's (or the
// world's) manager it records the configured topics in-process (typed ConstPtr subscriptions:
// zero-copy), on its own writer thread, into a rosbag. Parameters:
//   ~config_files / ~config_file  base YAML (config/flight_recorder.yaml) + overlays (presets)
//   ~overrides                    single keys, last overlay (shared nodelet_support policy)
//   ~topics                       replaces flight_recorder.topics: list of {topic, type} or
//                                 "TOPIC:PKG/MSG" entries, or one whitespace-separated string
//   ~bag_file                     replaces flight_recorder.bag_file
// Service ~close (std_srvs/Trigger): stop, write what is queued, close the bag (a scenario
// driver calls it before reading the bag). Unloading the nodelet closes it too.
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include <memory>
#include <mutex>
#include <pluginlib/class_list_macros.hpp>
#include <string>

#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/nodelet_support/nodelet_support.h"
#include "passive_force_control/recorder/bag_recorder.h"

namespace passive_force_control {

class FlightRecorderNodelet : public nodelet::Nodelet {
 public:
  ~FlightRecorderNodelet() override { closeBag(); }

 private:
  void onInit() override {
    ros::NodeHandle& nh = getNodeHandle();
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    const std::string mav = nodelet_support::resolveMavName(nh, pnh);
    diagnostics_ =
        nodelet_support::makeDiagnostics(nh, pnh, getName(), this, &FlightRecorderNodelet::diagnose,
                                         &mutex_, mav, "flight recorder " + getName());
    std::string refusal;
    try {
      recorder_ = std::make_unique<recorder::BagRecorder>(readConfig(pnh));
    } catch (const ParameterError& e) {
      refusal = e.what();
    } catch (const recorder::RecorderError& e) {
      refusal = e.what();
    }
    if (!refusal.empty()) {
      std::lock_guard<std::mutex> lock(mutex_);
      NODELET_ERROR("FlightRecorder %s: configuration refused: %s", getName().c_str(),
                    refusal.c_str());
      diagnostics_->refuse(refusal);
      return;
    }
    recorder_->setOverflowHandler([this](const std::string& topic, std::uint64_t total) {
      NODELET_ERROR_THROTTLE(1.0,
                             "FlightRecorder %s: queue full (%zu messages): a %s message was "
                             "dropped (%lu so far); raise flight_recorder.queue_capacity",
                             getName().c_str(), recorder_->config().queue_capacity, topic.c_str(),
                             static_cast<unsigned long>(total));
    });
    recorder_->start(nh);
    close_service_ = pnh.advertiseService("close", &FlightRecorderNodelet::onClose, this);
    std::string list;
    for (const auto& t : recorder_->topics()) list += " " + t;
    NODELET_DEBUG("FlightRecorder %s: recording %zu topics into %s (queue %zu, compression %s):%s",
                  getName().c_str(), recorder_->topics().size(),
                  recorder_->config().bag_file.c_str(), recorder_->config().queue_capacity,
                  recorder::toString(recorder_->config().compression), list.c_str());
  }

  static recorder::RecorderConfig readConfig(ros::NodeHandle& pnh) {
    const LayeredConfig layered = nodelet_support::loadComponentConfig(pnh);
    recorder::RecorderConfig config = recorder::recorderConfigFrom(layered.reader());
    XmlRpc::XmlRpcValue topics;
    if (pnh.getParam("topics", topics)) {
      const std::string key = pnh.resolveName("topics");
      config.topics = recorder::parseTopicList(nodelet_support::yamlFromXmlRpc(topics, key), key);
      if (config.topics.empty()) throw ParameterError(key, "is empty: nothing to record");
    }
    XmlRpc::XmlRpcValue bag;
    if (pnh.getParam("bag_file", bag)) {
      if (bag.getType() != XmlRpc::XmlRpcValue::TypeString) {
        throw ParameterError(pnh.resolveName("bag_file"), "must be a file name");
      }
      config.bag_file = static_cast<std::string>(bag);
      recorder::validateBagFile(config.bag_file, pnh.resolveName("bag_file"));
    }
    return config;
  }

  bool onClose(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
    res.success = closeBag(&res.message);
    return true;
  }

  bool closeBag(std::string* message = nullptr) {
    if (!recorder_) return false;
    try {
      recorder_->close();
    } catch (const recorder::RecorderError& e) {
      NODELET_ERROR("FlightRecorder %s: %s", getName().c_str(), e.what());
      if (message) *message = e.what();
      return false;
    }
    const recorder::RecorderStats s = recorder_->stats();
    const std::string summary = "closed " + recorder_->config().bag_file + ": " +
                                std::to_string(s.written) + " messages, " +
                                std::to_string(s.overflows) + " dropped (queue full), " +
                                std::to_string(s.write_errors) + " write errors";
    if (s.overflows > 0 || s.write_errors > 0) {
      NODELET_ERROR("FlightRecorder %s: %s", getName().c_str(), summary.c_str());
    } else {
      NODELET_INFO("FlightRecorder %s: %s", getName().c_str(), summary.c_str());
    }
    if (message) *message = summary;
    return s.overflows == 0 && s.write_errors == 0;
  }

  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
    if (!recorder_) return;
    const recorder::RecorderStats s = recorder_->stats();
    if (s.overflows > 0) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "messages dropped: queue full");
    } else if (s.write_errors > 0) {
      stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR,
                   "bag write errors: " + recorder_->firstWriteError());
    } else {
      stat.summary(diagnostic_msgs::DiagnosticStatus::OK,
                   recorder_->closed() ? "closed" : "recording");
    }
    stat.add("bag_file", recorder_->config().bag_file);
    stat.add("received", s.received);
    stat.add("written", s.written);
    stat.add("dropped_queue_full", s.overflows);
    stat.add("write_errors", s.write_errors);
    stat.add("queued", s.queued);
    stat.add("queue_high_water", s.high_water);
    stat.add("queue_capacity", recorder_->config().queue_capacity);
    stat.add("clamped_stamps", s.clamped_stamps);
    stat.add("receive_time_stamps", s.receive_stamps);
    for (std::size_t i = 0; i < recorder_->topics().size(); ++i) {
      stat.add(recorder_->topics()[i], s.written_per_topic[i]);
    }
  }

  std::mutex mutex_;
  std::unique_ptr<nodelet_support::ComponentDiagnostics> diagnostics_;
  std::unique_ptr<recorder::BagRecorder> recorder_;
  ros::ServiceServer close_service_;
};

}  // namespace passive_force_control

PLUGINLIB_EXPORT_CLASS(passive_force_control::FlightRecorderNodelet, nodelet::Nodelet)
