#pragma once

// The LinearMpc nodelet's ROS messages and diagnostics: the attitude-thrust command, the
// predicted path, the admittance state it reads (AdmittanceStatus) and its diagnostic values.
#include <diagnostic_updater/DiagnosticStatusWrapper.h>
#include <nav_msgs/Path.h>
#include <ros/time.h>

#include <string>

#include "passive_force_control/AdmittanceCoupling.h"
#include "passive_force_control/AttitudeThrust.h"
#include "passive_force_control/mpc/linear_mpc_supervisor.h"
#include "passive_force_control/mpc/reference_pairing.h"

namespace passive_force_control {

void fillAttitudeThrust(const mpc::AttitudeThrustCommand& cmd, const ros::Time& stamp,
                        const std::string& frame, AttitudeThrust* out);

/// The MPC's predicted positions, pose k stamped stamp + k dt.
template <typename Points>
void fillPredictedPath(const Points& points, double dt, const ros::Time& stamp,
                       const std::string& frame, nav_msgs::Path* path) {
  path->header.stamp = stamp;
  path->header.frame_id = frame;
  path->poses.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    auto& pose = path->poses[k];
    pose.header.frame_id = frame;
    pose.header.stamp = stamp + ros::Duration(k * dt);
    pose.pose.position.x = points[k].x();
    pose.pose.position.y = points[k].y();
    pose.pose.position.z = points[k].z();
    pose.pose.orientation.w = 1.0;
  }
}

/// The admittance's state for the MPC (docs/control_design.md): `model` (its axes, from its
/// configuration) with the engaged flag, enabled axes, offsets and admitted force of `msg`.
mpc::AdmittanceCoupling couplingFromMsg(const AdmittanceCoupling& msg,
                                        const mpc::AdmittanceCoupling& model);

void diagnoseLinearMpc(const mpc::LinearMpcSupervisor& supervisor,
                       const mpc::ReferencePairing& pairing,
                       diagnostic_updater::DiagnosticStatusWrapper& stat);

}  // namespace passive_force_control
