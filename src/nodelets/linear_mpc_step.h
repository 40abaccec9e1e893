#pragma once

// The LinearMpc nodelet's per-message work on the chain without roscpp: the odometry and
// reference messages' conversion, the core step (ReferencePairing + LinearMpcSupervisor) and
// the filling of the command message. ROS messages in, ROS message out; the nodelet logs,
// publishes and owns the core objects.
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Odometry.h>
#include <ros/time.h>

#include <string>

#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/mpc/linear_mpc_supervisor.h"
#include "passive_force_control/mpc/reference_pairing.h"
#include "passive_force_control/nodelet_support/odometry_conversion.h"

namespace passive_force_control {

/// A command computed for a released odometry sample (or none).
struct MpcCommandStep {
  bool computed = false;  // *command was filled: publish it
  mpc::PairingRelease release = mpc::PairingRelease::kPaired;
  double stamp = 0.0;  // of the released sample
  mpc::SupervisorStep step;
};

struct MpcOdometryStep {
  /// Not kNone: the message is unusable, nothing else was done (the nodelet's failsafe path).
  nodelet_support::OdometryProblem problem = nodelet_support::OdometryProblem::kNone;
  MpcCommandStep command;
};

struct MpcReferenceStep {
  std::string refused;  // why the reference was refused (counted), empty when accepted
  MpcCommandStep command;
};

class LinearMpcStep {
 public:
  /// Non-owning; both must outlive the step. The frames are copied.
  LinearMpcStep(mpc::LinearMpcSupervisor* supervisor, mpc::ReferencePairing* pairing,
                const std::string& world_frame, const std::string& command_frame);

  /// `now` is the node's clock, `wall_now` the wall clock [s].
  MpcOdometryStep onOdometry(const nav_msgs::Odometry& msg, double now, double wall_now,
                             AttitudeThrust* command);
  MpcReferenceStep onReference(const geometry_msgs::PoseStamped& msg, double now, double wall_now,
                               AttitudeThrust* command);
  /// The command of a released sample (the newest usable odometry: stamped heldStamp()).
  MpcCommandStep compute(const mpc::PairedOdometry& odometry, double now, double wall_now,
                         AttitudeThrust* command);

  /// Header stamp of the newest usable odometry message.
  const ros::Time& heldStamp() const { return held_stamp_; }
  bool inWorld(const std::string& frame) const { return frame.empty() || frame == world_frame_; }

 private:
  mpc::LinearMpcSupervisor* supervisor_;
  mpc::ReferencePairing* pairing_;
  std::string world_frame_, command_frame_;
  ros::Time held_stamp_;
};

}  // namespace passive_force_control
