#pragma once

// rostest helper: watches /diagnostics for the first real report (not the updater's "Node
// starting up") of the status whose name contains `status_name`: its level, summary and the
// value `error` (the one refusal format: summary "configuration refused", reason in `error`).
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>

#include <cstdint>
#include <mutex>
#include <string>

namespace passive_force_control::test {

class RefusalWatch {
 public:
  struct Report {
    bool seen = false;
    std::uint8_t level = 0;
    std::string message, error;
  };

  RefusalWatch(ros::NodeHandle& nh, std::string status_name)
      : status_name_(std::move(status_name)),
        sub_(nh.subscribe<diagnostic_msgs::DiagnosticArray>("/diagnostics", 100,
                                                            &RefusalWatch::onDiagnostics, this)) {}

  /// The report once seen, or the unseen one after `timeout` wall seconds.
  Report waitForReport(double timeout) const {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout);
    while (ros::WallTime::now() < deadline) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (report_.seen) return report_;
      }
      ros::WallDuration(0.05).sleep();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    return report_;
  }

 private:
  void onDiagnostics(const diagnostic_msgs::DiagnosticArray::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& s : m->status) {
      if (s.name.find(status_name_) == std::string::npos) continue;
      if (s.message == "Node starting up") continue;  // the updater's first report
      report_.seen = true;
      report_.level = s.level;
      report_.message = s.message;
      for (const auto& kv : s.values) {
        if (kv.key == "error") report_.error = kv.value;
      }
    }
  }

  std::string status_name_;
  mutable std::mutex mutex_;
  Report report_;
  ros::Subscriber sub_;
};

}  // namespace passive_force_control::test
