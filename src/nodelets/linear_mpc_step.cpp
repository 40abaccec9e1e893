#include "linear_mpc_step.h"

#include "linear_mpc_messages.h"

namespace passive_force_control {

LinearMpcStep::LinearMpcStep(mpc::LinearMpcSupervisor* supervisor, mpc::ReferencePairing* pairing,
                             const std::string& world_frame, const std::string& command_frame)
    : supervisor_(supervisor),
      pairing_(pairing),
      world_frame_(world_frame),
      command_frame_(command_frame) {}

MpcOdometryStep LinearMpcStep::onOdometry(const nav_msgs::Odometry& msg, double now,
                                          double wall_now, AttitudeThrust* command) {
  MpcOdometryStep out;
  nodelet_support::OdometryState s;
  out.problem = nodelet_support::odometryFromMsg(msg, world_frame_,
                                                 nodelet_support::kOdometryQuaternionTolerance, &s);
  if (out.problem != nodelet_support::OdometryProblem::kNone) return out;
  held_stamp_ = msg.header.stamp;  // the pairing holds (or releases) this newest sample
  const auto released = pairing_->onOdometry(
      {s.position, s.velocity_world, s.orientation, s.angular_velocity_body}, s.stamp, wall_now);
  if (released) out.command = compute(*released, now, wall_now, command);
  return out;
}

MpcReferenceStep LinearMpcStep::onReference(const geometry_msgs::PoseStamped& msg, double now,
                                            double wall_now, AttitudeThrust* command) {
  MpcReferenceStep out;
  mpc::MpcReferencePoint r;
  if (!inWorld(msg.header.frame_id)) {
    out.refused = "in frame '" + msg.header.frame_id + "', expected '" + world_frame_ + "'";
  } else if (!nodelet_support::positionYawFromMsg(msg.pose.position, msg.pose.orientation,
                                                  nodelet_support::kOdometryQuaternionTolerance,
                                                  &r.position, &r.yaw)) {
    out.refused = "not finite or bad quaternion";
  }
  if (!out.refused.empty()) {
    supervisor_->countRejectedReference("reference " + out.refused);
  } else if (const auto check = supervisor_->setReference(r);
             check != mpc::ReferenceCheck::kAccepted) {
    out.refused = mpc::toString(check);  // counted by the supervisor
  }
  // Refused or not, the admittance has answered this step: its command may be computed.
  if (const auto held = pairing_->onReference(msg.header.stamp.toSec())) {
    out.command = compute(*held, now, wall_now, command);
  }
  return out;
}

MpcCommandStep LinearMpcStep::compute(const mpc::PairedOdometry& odometry, double now,
                                      double wall_now, AttitudeThrust* command) {
  MpcCommandStep out;
  out.release = odometry.release;
  out.stamp = odometry.stamp;
  out.step = supervisor_->onOdometry(odometry.state, odometry.stamp, now, wall_now);
  fillAttitudeThrust(out.step.command, held_stamp_, command_frame_, command);
  out.computed = true;
  return out;
}

}  // namespace passive_force_control
