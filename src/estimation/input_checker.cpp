#include "passive_force_control/estimation/input_checker.h"

#include <cmath>

#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::estimation {

const char* toString(InputVerdict verdict) {
  switch (verdict) {
    case InputVerdict::kAccepted:
      return "accepted";
    case InputVerdict::kNonFinite:
      return "NaN or Inf in the message";
    case InputVerdict::kQuaternionNotUnit:
      return "orientation quaternion is not unit";
    case InputVerdict::kStampNotIncreasing:
      return "stamp repeated or went backwards";
    case InputVerdict::kWrongSize:
      return "wrong number of rotor speeds";
    case InputVerdict::kOutOfRange:
      return "rotor speed negative or beyond the vehicle's limit";
  }
  return "unknown";
}

InputChecker::InputChecker(const ForceEstimatorParameters& params, double max_rotor_speed)
    : quaternion_tolerance_(params.quaternion_norm_tolerance),
      speed_limit_(params.max_rotor_speed_factor * max_rotor_speed) {}

InputVerdict InputChecker::checkOdometry(OdometryMeasurement& m) const {
  if (!std::isfinite(m.time) || !m.position.allFinite() || !m.velocity.allFinite() ||
      !m.orientation.coeffs().allFinite() || !m.angular_velocity.allFinite()) {
    return InputVerdict::kNonFinite;
  }
  // Finite here, so false means only "not unit"; on success the orientation is normalized.
  if (!model::normalizedUnitQuaternion(m.orientation, quaternion_tolerance_, &m.orientation)) {
    return InputVerdict::kQuaternionNotUnit;
  }
  return InputVerdict::kAccepted;
}

InputVerdict InputChecker::checkRotorSpeeds(double time, const double* speeds, std::size_t count,
                                            model::RotorVector& out) const {
  if (count != static_cast<std::size_t>(model::kRotorCount) || speeds == nullptr) {
    return InputVerdict::kWrongSize;
  }
  if (!std::isfinite(time)) return InputVerdict::kNonFinite;
  for (std::size_t i = 0; i < count; ++i) {
    if (!std::isfinite(speeds[i])) return InputVerdict::kNonFinite;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (speeds[i] < 0.0 || speeds[i] > speed_limit_) return InputVerdict::kOutOfRange;
  }
  for (std::size_t i = 0; i < count; ++i) out[static_cast<int>(i)] = speeds[i];
  return InputVerdict::kAccepted;
}

}  // namespace passive_force_control::estimation
