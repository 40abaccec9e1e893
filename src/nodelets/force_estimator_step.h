#pragma once

// The ForceEstimator nodelet's per-message work without roscpp: message conversion, the core
// step (UsqueForceEstimator + EstimatorMonitor + HoverOffsetCalibration) and the filling of the
// chain's output message. ROS messages in, ROS message out; the nodelet only logs, publishes
// and owns the objects. test_nodelet_steps_no_allocation counts its allocations.
#include <geometry_msgs/WrenchStamped.h>
#include <nav_msgs/Odometry.h>

#include <string>

#include "passive_force_control/RotorSpeeds.h"
#include "passive_force_control/estimation/estimator_monitor.h"
#include "passive_force_control/estimation/hover_offset_calibration.h"
#include "passive_force_control/estimation/usque_force_estimator.h"

namespace passive_force_control {

/// What one odometry message did (the nodelet's log lines and publications follow from it).
struct EstimatorOdometryOutcome {
  const char* rejected = nullptr;  // why it was refused (conversion or core), else nullptr
  bool fused = false;              // predicted + updated at its stamp: the wrench step ran
  estimation::EstimateValidity before = estimation::EstimateValidity::kUninitialized;
  estimation::EstimateValidity now = estimation::EstimateValidity::kUninitialized;
  estimation::EstimatorRepairs repairs;  // what the core repaired on this message
  bool calibrated = false;               // the hover offset calibration finished here
  bool wrench = false;                   // the wrench message was filled: publish it
};

class ForceEstimatorStep {
 public:
  /// Non-owning; all must outlive the step. `world_frame` is copied.
  ForceEstimatorStep(estimation::UsqueForceEstimator* estimator,
                     estimation::EstimatorMonitor* monitor,
                     estimation::HoverOffsetCalibration* calibration, bool publish_invalid_wrench,
                     const std::string& world_frame);

  estimation::InputVerdict onRotorSpeeds(const RotorSpeeds& msg);

  /// Converts and fuses `msg`; when fused and the estimate is valid (or invalid wrenches are
  /// published) fills `*wrench` (stamp, world frame, offset-corrected force, torque.z about z_B).
  EstimatorOdometryOutcome onOdometry(const nav_msgs::Odometry& msg,
                                      geometry_msgs::WrenchStamped* wrench);

 private:
  estimation::UsqueForceEstimator* estimator_;
  estimation::EstimatorMonitor* monitor_;
  estimation::HoverOffsetCalibration* calibration_;
  bool publish_invalid_wrench_;
  std::string world_frame_;
};

}  // namespace passive_force_control
