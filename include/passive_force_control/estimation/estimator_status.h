#pragma once

#include <array>
#include <cstdint>

namespace passive_force_control::estimation {

/// Why the estimate is (not) usable.
enum class EstimateValidity : std::uint8_t {
  kUninitialized = 0,     // no accepted odometry with rotor speeds yet
  kValid = 1,             // rotor speeds fresh, force/torque std below the validity limits
  kConverging = 2,        // after start or a gap reset: covariance still above the limits
  kStaleRotorSpeeds = 3,  // rotor speeds older than rotor_speed_timeout: covariance inflated
};

const char* toString(EstimateValidity validity);

/// Counters of everything the estimator refused or repaired (for diagnostics and tests).
struct EstimatorCounters {
  std::uint64_t odometry_accepted = 0;
  std::uint64_t odometry_non_finite = 0;
  std::uint64_t odometry_quaternion_rejected = 0;
  std::uint64_t odometry_quaternion_normalized = 0;
  std::uint64_t odometry_stamp_rejected = 0;
  std::uint64_t odometry_wrong_frame = 0;  // refused by the message conversion (EstimatorMonitor)
  std::uint64_t odometry_without_rotor_speeds = 0;  // dropped before the first rotor sample
  std::uint64_t rotor_accepted = 0;
  std::uint64_t rotor_non_finite = 0;
  std::uint64_t rotor_wrong_size = 0;
  std::uint64_t rotor_out_of_range = 0;
  std::uint64_t rotor_stamp_rejected = 0;
  std::uint64_t clock_resets = 0;         // stamp jumped back > clock_reset_threshold: restart
  std::uint64_t gap_resets = 0;           // odometry gap > max_gap: restarted from measurement
  std::uint64_t stale_rotor_steps = 0;    // predictions made with stale rotor speeds
  std::uint64_t cholesky_failures = 0;    // covariance reset to P_0
  std::uint64_t innovation_failures = 0;  // S = H P H' + R not positive definite: update skipped
  std::uint64_t impacts = 0;  // horizontal velocity innovation above impact_gate: force step added
};

/// A counter with its name in reports (the diagnostics key).
struct NamedCounter {
  const char* name;
  std::uint64_t value;
};
/// Every counter of `c` with its report name, in report order.
std::array<NamedCounter, 18> namedCounters(const EstimatorCounters& c);

}  // namespace passive_force_control::estimation
