#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "passive_force_control/estimation/estimator_status.h"
#include "passive_force_control/estimation/usque_force_estimator.h"
#include "passive_force_control/model/parameter_reader.h"

namespace passive_force_control::estimation {

/// The wrapper's settings (`publishing:` in force_estimator.yaml), validated like the core's.
struct EstimatorOutputSettings {
  double diagnostics_period = 1.0;        // s
  double expected_odometry_rate = 100.0;  // Hz, for the rate check
  bool publish_invalid_wrench = false;    // false: external_wrench only while valid

  /// Throws ParameterError naming `key_prefix` + the key.
  void validate(const std::string& key_prefix = "") const;
  /// Reads `publishing:` if the root has it; missing keys keep their defaults.
  static EstimatorOutputSettings fromYaml(const ParameterReader& root);
};

/// Why the message conversion refused an odometry message before the filter saw it.
enum class OdometryRefusal { kNonFinite, kQuaternionNotUnit, kWrongFrame, kNoStamp };

/// What the filter repaired while it took one message (from its counters before and after).
struct EstimatorRepairs {
  bool cholesky_failure = false;    // covariance reset to P_0
  bool innovation_failure = false;  // update skipped, covariance reset
  bool clock_reset = false;         // stamps jumped back: filter restarted
  bool gap_reset = false;           // odometry gap over max_gap: restarted from the measurement
};
EstimatorRepairs repairsBetween(const EstimatorCounters& before, const EstimatorCounters& after);

/// All refused odometry / rotor-speed messages in `c` (what the status message reports).
std::uint64_t odometryRejected(const EstimatorCounters& c);
std::uint64_t rotorSpeedsRejected(const EstimatorCounters& c);

/// The values of diagnostic_msgs/DiagnosticStatus OK, WARN, ERROR.
enum class HealthLevel : std::uint8_t { kOk = 0, kWarn = 1, kError = 2 };

/// One diagnostics report: level, summary, input rates over the period.
struct EstimatorHealth {
  HealthLevel level = HealthLevel::kError;
  const char* summary = "";
  double odometry_rate = 0.0;  // Hz
  double rotor_rate = 0.0;     // Hz
};

/// The wrapper's bookkeeping, without ROS: the messages the conversion refused (added to the
/// filter's counters in the same fields, so that every refused message is counted once however
/// far it came), the input rates per diagnostics period, and the health verdict.
class EstimatorMonitor {
 public:
  EstimatorMonitor(double expected_odometry_rate, double start_time);

  void countOdometryMessage() { ++odometry_messages_; }
  void countRotorSpeedsMessage() { ++rotor_messages_; }
  void refuseOdometry(OdometryRefusal why);

  /// The filter's counters plus the refusals: NaN/Inf -> odometry_non_finite, quaternion ->
  /// odometry_quaternion_rejected, zero stamp -> odometry_stamp_rejected, wrong frame ->
  /// odometry_wrong_frame.
  EstimatorCounters totals(const EstimatorCounters& core) const;

  /// The report for the period that ends at `now` (s, any steady clock); starts the next one.
  /// Valid: OK, or WARN when the odometry rate is below half the expected one or input was
  /// rejected since the last report. No estimate yet: ERROR. Otherwise WARN with the validity.
  EstimatorHealth assess(double now, EstimateValidity validity, const EstimatorCounters& core);

 private:
  double expected_rate_;
  double period_start_;
  std::uint64_t odometry_messages_ = 0;
  std::uint64_t rotor_messages_ = 0;
  std::uint64_t reported_rejected_ = 0;
  EstimatorCounters refused_;  // only the odometry fields the conversion can refuse
};

/// nav_msgs/Odometry covariances of the estimate (row-major 6x6): pose [position, attitude]
/// in the world frame, twist [linear, angular] in the body frame (R' P_vv R; P_ww is body).
void odometryCovariances(const UsqueForceEstimator& estimator,
                         Eigen::Matrix<double, 6, 6, Eigen::RowMajor>* pose,
                         Eigen::Matrix<double, 6, 6, Eigen::RowMajor>* twist);

/// [largest force std over the axes (N), yaw torque std (N m)] of the estimate.
Eigen::Vector2d wrenchStd(const UsqueForceEstimator& estimator);

}  // namespace passive_force_control::estimation
