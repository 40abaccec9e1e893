#include "force_estimator_status_message.h"

namespace passive_force_control {

void fillForceEstimatorStatus(const estimation::UsqueForceEstimator& estimator,
                              const estimation::EstimatorCounters& c,
                              const estimation::HoverOffsetCalibration& calibration,
                              ForceEstimatorStatus* st) {
  st->validity = static_cast<std::uint8_t>(estimator.validity());
  st->valid = estimator.valid();
  if (estimator.initialized()) {
    const Eigen::Vector2d std_dev = estimation::wrenchStd(estimator);
    st->force_std_max = std_dev.x();
    st->torque_std = std_dev.y();
  }
  st->odometry_accepted = c.odometry_accepted;
  st->odometry_rejected = estimation::odometryRejected(c);
  st->rotor_speeds_accepted = c.rotor_accepted;
  st->rotor_speeds_rejected = estimation::rotorSpeedsRejected(c);
  st->clock_resets = c.clock_resets;
  st->gap_resets = c.gap_resets;
  st->stale_rotor_steps = c.stale_rotor_steps;
  st->cholesky_failures = c.cholesky_failures;
  st->impacts = c.impacts;
  // The message's CALIBRATION_* values follow HoverOffsetCalibration::Phase.
  st->offset_calibration = static_cast<std::uint8_t>(calibration.phase());
  for (int i = 0; i < 4; ++i) st->offset[i] = calibration.offset()[i];
}

}  // namespace passive_force_control
