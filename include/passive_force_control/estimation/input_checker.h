#pragma once

#include <cstddef>

#include "passive_force_control/estimation/force_estimator_parameters.h"
#include "passive_force_control/estimation/odometry_measurement.h"
#include "passive_force_control/model/firefly_parameters.h"

namespace passive_force_control::estimation {

/// Verdict on one input message. Everything but kAccepted leaves the filter untouched.
enum class InputVerdict {
  kAccepted,
  kNonFinite,           // NaN or Inf anywhere
  kQuaternionNotUnit,   // | |q| - 1 | > tolerance
  kStampNotIncreasing,  // repeated or backwards stamp
  kWrongSize,           // rotor array size != rotor count
  kOutOfRange,          // negative or impossible rotor speed
};

const char* toString(InputVerdict verdict);

/// Core-side validation of the untrusted inputs; the nodelet only converts and forwards.
class InputChecker {
 public:
  InputChecker(const ForceEstimatorParameters& params, double max_rotor_speed);

  /// Checks finiteness and the quaternion norm; on kAccepted `m.orientation` is normalized.
  InputVerdict checkOdometry(OdometryMeasurement& m) const;
  /// Checks size, finiteness and range; on kAccepted copies the speeds into `out`.
  InputVerdict checkRotorSpeeds(double time, const double* speeds, std::size_t count,
                                model::RotorVector& out) const;

 private:
  double quaternion_tolerance_;
  double speed_limit_;
};

}  // namespace passive_force_control::estimation
