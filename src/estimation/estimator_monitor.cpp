#include "passive_force_control/estimation/estimator_monitor.h"

#include <cmath>

#include "passive_force_control/model/parameter_error.h"

namespace passive_force_control::estimation {

void EstimatorOutputSettings::validate(const std::string& key_prefix) const {
  const auto require_positive = [&key_prefix](double value, const char* key) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw ParameterError(key_prefix + key, "must be > 0 and finite");
    }
  };
  require_positive(diagnostics_period, "diagnostics_period");
  require_positive(expected_odometry_rate, "expected_odometry_rate");
}

EstimatorOutputSettings EstimatorOutputSettings::fromYaml(const ParameterReader& root) {
  EstimatorOutputSettings s;
  if (!root.has("publishing")) return s;
  const ParameterReader r = root.child("publishing");
  s.diagnostics_period = r.positive("diagnostics_period", s.diagnostics_period);
  s.expected_odometry_rate = r.positive("expected_odometry_rate", s.expected_odometry_rate);
  s.publish_invalid_wrench = r.boolean("publish_invalid_wrench", s.publish_invalid_wrench);
  s.validate(r.fullKey(""));
  return s;
}

EstimatorRepairs repairsBetween(const EstimatorCounters& before, const EstimatorCounters& after) {
  EstimatorRepairs r;
  r.cholesky_failure = after.cholesky_failures > before.cholesky_failures;
  r.innovation_failure = after.innovation_failures > before.innovation_failures;
  r.clock_reset = after.clock_resets > before.clock_resets;
  r.gap_reset = after.gap_resets > before.gap_resets;
  return r;
}

std::uint64_t odometryRejected(const EstimatorCounters& c) {
  return c.odometry_non_finite + c.odometry_quaternion_rejected + c.odometry_stamp_rejected +
         c.odometry_wrong_frame;
}

std::uint64_t rotorSpeedsRejected(const EstimatorCounters& c) {
  return c.rotor_non_finite + c.rotor_wrong_size + c.rotor_out_of_range + c.rotor_stamp_rejected;
}

EstimatorMonitor::EstimatorMonitor(double expected_odometry_rate, double start_time)
    : expected_rate_(expected_odometry_rate), period_start_(start_time) {}

void EstimatorMonitor::refuseOdometry(OdometryRefusal why) {
  switch (why) {
    case OdometryRefusal::kNonFinite:
      ++refused_.odometry_non_finite;
      break;
    case OdometryRefusal::kQuaternionNotUnit:
      ++refused_.odometry_quaternion_rejected;
      break;
    case OdometryRefusal::kWrongFrame:
      ++refused_.odometry_wrong_frame;
      break;
    case OdometryRefusal::kNoStamp:
      ++refused_.odometry_stamp_rejected;
      break;
  }
}

EstimatorCounters EstimatorMonitor::totals(const EstimatorCounters& core) const {
  EstimatorCounters t = core;
  t.odometry_non_finite += refused_.odometry_non_finite;
  t.odometry_quaternion_rejected += refused_.odometry_quaternion_rejected;
  t.odometry_stamp_rejected += refused_.odometry_stamp_rejected;
  t.odometry_wrong_frame += refused_.odometry_wrong_frame;
  return t;
}

EstimatorHealth EstimatorMonitor::assess(double now, EstimateValidity validity,
                                         const EstimatorCounters& core) {
  EstimatorHealth h;
  const double elapsed = now - period_start_;
  h.odometry_rate = elapsed > 0.0 ? odometry_messages_ / elapsed : 0.0;
  h.rotor_rate = elapsed > 0.0 ? rotor_messages_ / elapsed : 0.0;
  odometry_messages_ = rotor_messages_ = 0;
  period_start_ = now;

  const EstimatorCounters t = totals(core);
  const std::uint64_t rejected = odometryRejected(t) + rotorSpeedsRejected(t);
  if (validity == EstimateValidity::kValid) {
    if (h.odometry_rate < 0.5 * expected_rate_) {
      h = {HealthLevel::kWarn, "odometry rate low", h.odometry_rate, h.rotor_rate};
    } else if (rejected > reported_rejected_) {
      h = {HealthLevel::kWarn, "valid, rejected input", h.odometry_rate, h.rotor_rate};
    } else {
      h = {HealthLevel::kOk, "valid", h.odometry_rate, h.rotor_rate};
    }
  } else if (validity == EstimateValidity::kUninitialized) {
    h = {HealthLevel::kError, "no estimate", h.odometry_rate, h.rotor_rate};
  } else {
    h = {HealthLevel::kWarn, toString(validity), h.odometry_rate, h.rotor_rate};
  }
  reported_rejected_ = rejected;
  return h;
}

void odometryCovariances(const UsqueForceEstimator& estimator,
                         Eigen::Matrix<double, 6, 6, Eigen::RowMajor>* pose,
                         Eigen::Matrix<double, 6, 6, Eigen::RowMajor>* twist) {
  using E = UsqueForceEstimator;
  const E::Covariance& p = estimator.covariance();
  const Eigen::Matrix3d r_wb = estimator.bodyState().orientation.toRotationMatrix();
  *pose << p.block<3, 3>(E::kPosition, E::kPosition), p.block<3, 3>(E::kPosition, E::kAttitude),
      p.block<3, 3>(E::kAttitude, E::kPosition), p.block<3, 3>(E::kAttitude, E::kAttitude);
  twist->setZero();
  twist->topLeftCorner<3, 3>() =
      r_wb.transpose() * p.block<3, 3>(E::kVelocity, E::kVelocity) * r_wb;
  twist->bottomRightCorner<3, 3>() = p.block<3, 3>(E::kAngularVelocity, E::kAngularVelocity);
}

Eigen::Vector2d wrenchStd(const UsqueForceEstimator& estimator) {
  const UsqueForceEstimator::WrenchCovariance c = estimator.wrenchCovariance();
  return {std::sqrt(c.diagonal().head<3>().maxCoeff()), std::sqrt(c(3, 3))};
}

}  // namespace passive_force_control::estimation
