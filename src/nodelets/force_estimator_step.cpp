#include "force_estimator_step.h"

#include "passive_force_control/nodelet_support/odometry_conversion.h"

namespace passive_force_control {

namespace {
using estimation::OdometryRefusal;
using nodelet_support::OdometryProblem;

OdometryRefusal refusalOf(OdometryProblem p) {
  if (p == OdometryProblem::kQuaternionNotUnit) return OdometryRefusal::kQuaternionNotUnit;
  if (p == OdometryProblem::kWrongFrame) return OdometryRefusal::kWrongFrame;
  if (p == OdometryProblem::kNoStamp) return OdometryRefusal::kNoStamp;
  return OdometryRefusal::kNonFinite;
}
}  // namespace

ForceEstimatorStep::ForceEstimatorStep(estimation::UsqueForceEstimator* estimator,
                                       estimation::EstimatorMonitor* monitor,
                                       estimation::HoverOffsetCalibration* calibration,
                                       bool publish_invalid_wrench, const std::string& world_frame)
    : estimator_(estimator),
      monitor_(monitor),
      calibration_(calibration),
      publish_invalid_wrench_(publish_invalid_wrench),
      world_frame_(world_frame) {}

estimation::InputVerdict ForceEstimatorStep::onRotorSpeeds(const RotorSpeeds& msg) {
  monitor_->countRotorSpeedsMessage();
  const auto& n = msg.angular_velocities;
  return estimator_->addRotorSpeeds(msg.header.stamp.toSec(), n.data(), n.size());
}

EstimatorOdometryOutcome ForceEstimatorStep::onOdometry(const nav_msgs::Odometry& msg,
                                                        geometry_msgs::WrenchStamped* wrench) {
  EstimatorOdometryOutcome out;
  monitor_->countOdometryMessage();
  out.before = estimator_->validity();
  nodelet_support::OdometryState s;
  const OdometryProblem problem = nodelet_support::odometryFromMsg(
      msg, world_frame_, nodelet_support::kOdometryQuaternionTolerance, &s);
  if (problem != OdometryProblem::kNone) {
    monitor_->refuseOdometry(refusalOf(problem));
    out.rejected = nodelet_support::toString(problem);
    out.now = out.before;
    return out;
  }
  const estimation::EstimatorCounters counted = estimator_->counters();
  // The raw quaternion: the core applies its own (tighter) tolerance and counts repairs.
  const estimation::InputVerdict verdict = estimator_->addOdometry(
      {s.stamp, s.position, s.velocity_world, s.raw_orientation, s.angular_velocity_body});
  out.repairs = estimation::repairsBetween(counted, estimator_->counters());
  out.now = estimator_->validity();
  if (verdict != estimation::InputVerdict::kAccepted) {
    out.rejected = estimation::toString(verdict);
    return out;
  }
  // Not initialized (no rotor speeds yet) or not fused at this stamp: no wrench step.
  out.fused = estimator_->initialized() && estimator_->time() == msg.header.stamp.toSec();
  if (!out.fused) return out;

  const model::RigidBodyState& b = estimator_->bodyState();
  const model::ExternalWrench& w = estimator_->wrench();
  const bool valid = out.now == estimation::EstimateValidity::kValid;
  const Eigen::Vector4d raw(w.force.x(), w.force.y(), w.force.z(), w.yaw_torque);
  out.calibrated =
      calibration_->step(msg.header.stamp.toSec(), raw, valid, b.velocity, b.angular_velocity);
  if (!valid && !publish_invalid_wrench_) return out;
  const Eigen::Vector4d c = calibration_->corrected(raw);
  wrench->header.stamp = msg.header.stamp;
  wrench->header.frame_id = world_frame_;
  wrench->wrench.force.x = c[0];
  wrench->wrench.force.y = c[1];
  wrench->wrench.force.z = c[2];
  wrench->wrench.torque.x = 0.0;  // about z_B only (paper IV)
  wrench->wrench.torque.y = 0.0;
  wrench->wrench.torque.z = c[3];
  out.wrench = true;
  return out;
}

}  // namespace passive_force_control
