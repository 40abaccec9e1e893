#include "admittance_step.h"

#include <tf2_eigen/tf2_eigen.h>

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control {

AdmittanceStep::AdmittanceStep(admittance::AdmittanceRunner* runner, const std::string& world_frame,
                               bool chain_lockstep)
    : runner_(runner), world_frame_(world_frame), chain_lockstep_(chain_lockstep) {}

AdmittanceWrenchStep AdmittanceStep::onWrench(const geometry_msgs::WrenchStamped& msg, double now,
                                              geometry_msgs::PoseStamped* reference) {
  AdmittanceWrenchStep out;
  if (msg.header.frame_id != world_frame_) {
    out.wrong_frame = true;
    return out;
  }
  const auto& f = msg.wrench.force;
  const double stamp = msg.header.stamp.toSec();
  out.outcome = runner_->addWrench(stamp, Eigen::Vector4d(f.x, f.y, f.z, msg.wrench.torque.z),
                                   chain_lockstep_ ? stamp : now);
  if (out.outcome.result == admittance::AdmittanceWrenchResult::kStepped) {
    fillReference(msg.header.stamp, out.outcome.reference, reference);
    out.reference = true;
  }
  return out;
}

void AdmittanceStep::fillReference(const ros::Time& stamp, const admittance::AdmittancePose& pose,
                                   geometry_msgs::PoseStamped* out) const {
  out->header.stamp = stamp;
  out->header.frame_id = world_frame_;
  out->pose.position = tf2::toMsg(pose.position);
  out->pose.orientation = tf2::toMsg(model::quaternionFromRollPitchYaw(0.0, 0.0, pose.yaw));
}

}  // namespace passive_force_control
