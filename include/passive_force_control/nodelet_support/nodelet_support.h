#pragma once

// What every nodelet of the stack does the same way: its vehicle name, its configuration (base
// YAML + overlays + single-key overrides from private ROS parameters), the policy for a refused
// configuration, and a 1 Hz diagnostics timer.
#include <diagnostic_updater/diagnostic_updater.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcValue.h>
#include <yaml-cpp/yaml.h>

#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "passive_force_control/model/layered_config.h"

namespace passive_force_control::nodelet_support {

/// `~mav_name`, else `mav_name` in the namespace, else the namespace's last element.
std::string resolveMavName(const ros::NodeHandle& nh, const ros::NodeHandle& pnh);

/// `~world_frame` (default "world").
std::string resolveWorldFrame(const ros::NodeHandle& pnh);

/// An XML-RPC value (a ROS parameter) as YAML; throws ParameterError naming `key` for a type
/// YAML cannot carry (binary, dates).
YAML::Node yamlFromXmlRpc(const XmlRpc::XmlRpcValue& value, const std::string& key);

/// A component's configuration from private parameters:
///   `~<files_param>`     a list of files (base first, overlays after) or one file;
///   `~overrides`         a mapping of single keys (`{admittance: {stale_timeout: 0.2}}`)
///                        overlaid last, with the same unknown-key and type checks.
/// `files_param` is e.g. "config_files"; the singular `~config_file` is accepted too.
/// Throws ParameterError naming the parameter, the file or the key.
LayeredConfig loadComponentConfig(const ros::NodeHandle& pnh,
                                  const std::string& files_param = "config_files");

/// Diagnostics of one component on a 1 Hz wall timer, guarded by the nodelet's mutex, and the
/// one policy for a refused configuration: an ERROR log line and an ERROR diagnostic
/// ("configuration refused", value `error` = the reason), no subscriptions (the caller returns from
/// onInit), never a crash or a silent default.
class ComponentDiagnostics {
 public:
  using Task = std::function<void(diagnostic_updater::DiagnosticStatusWrapper&)>;

  /// `name` is the status name (e.g. "force estimator firefly1"); `task` fills it while the
  /// configuration is accepted; `mutex` is held while it runs.
  ComponentDiagnostics(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& node_name,
                       const std::string& hardware_id, const std::string& name, Task task,
                       std::mutex* mutex, double period = 1.0);

  /// Records the refusal and reports it at once; the caller logs its own context.
  void refuse(const std::string& reason);
  bool refused() const { return !refusal_.empty(); }
  const std::string& refusal() const { return refusal_; }
  void forceUpdate();

 private:
  void run(diagnostic_updater::DiagnosticStatusWrapper& stat);
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  Task task_;
  std::mutex* mutex_;
  std::string refusal_;
  ros::WallTimer timer_;
};

/// The diagnostics of `component` (a nodelet), filled by its member `task` under `mutex`:
///   diagnostics_ = makeDiagnostics(nh, pnh, getName(), this, &Self::diagnose, &mutex_, id, name);
template <class Component>
std::unique_ptr<ComponentDiagnostics> makeDiagnostics(
    ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& node_name, Component* component,
    void (Component::*task)(diagnostic_updater::DiagnosticStatusWrapper&), std::mutex* mutex,
    const std::string& hardware_id, const std::string& name, double period = 1.0) {
  return std::make_unique<ComponentDiagnostics>(
      nh, pnh, node_name, hardware_id, name,
      [component, task](diagnostic_updater::DiagnosticStatusWrapper& s) { (component->*task)(s); },
      mutex, period);
}

}  // namespace passive_force_control::nodelet_support
