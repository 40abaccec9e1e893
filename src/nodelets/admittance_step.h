#pragma once

// The AdmittanceController nodelet's per-message work on the chain without roscpp: the wrench
// message's conversion, the core step (AdmittanceRunner) and the filling of the reference
// message. ROS messages in, ROS message out; the nodelet logs, publishes and owns the runner.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>

#include <string>

#include "passive_force_control/admittance/admittance_runner.h"

namespace passive_force_control {

struct AdmittanceWrenchStep {
  bool wrong_frame = false;  // not in the world frame: the nodelet refuses it (and counts)
  admittance::AdmittanceWrenchOutcome outcome;
  bool reference = false;  // the reference message was filled: publish it
};

class AdmittanceStep {
 public:
  /// Non-owning; the runner must outlive the step. `world_frame` is copied.
  AdmittanceStep(admittance::AdmittanceRunner* runner, const std::string& world_frame,
                 bool chain_lockstep);

  /// One external_wrench sample; `now` is the node's clock [s] (in the chain lockstep the
  /// sample's stamp is the arrival time instead, so that the hold does not depend on the load).
  AdmittanceWrenchStep onWrench(const geometry_msgs::WrenchStamped& msg, double now,
                                geometry_msgs::PoseStamped* reference);

  /// The reference message: position and yaw of `pose` (level attitude), world frame.
  void fillReference(const ros::Time& stamp, const admittance::AdmittancePose& pose,
                     geometry_msgs::PoseStamped* out) const;

 private:
  admittance::AdmittanceRunner* runner_;
  std::string world_frame_;
  bool chain_lockstep_;
};

}  // namespace passive_force_control
