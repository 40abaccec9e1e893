#include "passive_force_control/bridge/message_checks.h"

#include <algorithm>
#include <cmath>

#include "passive_force_control/model/parameter_error.h"
#include "passive_force_control/model/quaternion_utils.h"

namespace passive_force_control::bridge {

namespace {

bool finite(double v) {
  return std::isfinite(v);
}

template <std::size_t N>
bool allFinite(const double (&values)[N]) {
  return std::all_of(std::begin(values), std::end(values), finite);
}

/// Clamps v into [lo, hi]; tells whether it had to.
bool clampInPlace(double lo, double hi, double* v) {
  const double clamped = std::clamp(*v, lo, hi);
  const bool changed = clamped != *v;
  *v = clamped;
  return changed;
}

}  // namespace

CommandLimits CommandLimits::forVehicle(const model::FireflyParameters& vehicle, double max_tilt,
                                        double max_yaw_rate) {
  CommandLimits limits;
  limits.max_tilt = max_tilt;
  limits.max_yaw_rate = max_yaw_rate;
  limits.min_thrust = 0.0;
  limits.max_thrust = vehicle.maxThrust();
  return limits;
}

void CommandLimits::validate(const std::string& prefix) const {
  if (!finite(max_tilt) || max_tilt <= 0.0 || max_tilt >= M_PI / 2) {
    throw ParameterError(prefix + "max_tilt", "must be in (0, pi/2) rad");
  }
  if (!finite(max_yaw_rate) || max_yaw_rate <= 0.0) {
    throw ParameterError(prefix + "max_yaw_rate", "must be positive and finite");
  }
  if (!finite(min_thrust) || min_thrust < 0.0) {
    throw ParameterError(prefix + "min_thrust", "must be >= 0 and finite");
  }
  if (!finite(max_thrust) || max_thrust <= min_thrust) {
    throw ParameterError(prefix + "max_thrust", "must be finite and above min_thrust");
  }
}

const char* toString(CommandCheck check) {
  switch (check) {
    case CommandCheck::kOk:
      return "ok";
    case CommandCheck::kClamped:
      return "clamped into the limits";
    case CommandCheck::kRejectedNonFinite:
      return "rejected: non-finite value";
  }
  return "unknown";
}

CommandCheck sanitizeCommand(const CommandLimits& limits, AttitudeThrustValues* command) {
  if (!finite(command->roll) || !finite(command->pitch) || !finite(command->yaw_rate) ||
      !finite(command->thrust)) {
    return CommandCheck::kRejectedNonFinite;
  }
  bool clamped = clampInPlace(-limits.max_tilt, limits.max_tilt, &command->roll);
  clamped |= clampInPlace(-limits.max_tilt, limits.max_tilt, &command->pitch);
  clamped |= clampInPlace(-limits.max_yaw_rate, limits.max_yaw_rate, &command->yaw_rate);
  clamped |= clampInPlace(limits.min_thrust, limits.max_thrust, &command->thrust);
  return clamped ? CommandCheck::kClamped : CommandCheck::kOk;
}

const char* toString(StateCheck check) {
  switch (check) {
    case StateCheck::kOk:
      return "ok";
    case StateCheck::kNonFinite:
      return "non-finite value";
    case StateCheck::kBadStamp:
      return "stamp outside the ROS time range";
    case StateCheck::kNonUnitQuaternion:
      return "non-unit quaternion";
  }
  return "unknown";
}

StateCheck checkVehicleState(double quaternion_tolerance, pfc_lcm::vehicle_state_t* state) {
  if (!finite(state->stamp) || !finite(state->sent_time) || !allFinite(state->position) ||
      !allFinite(state->velocity) || !allFinite(state->orientation) ||
      !allFinite(state->angular_velocity)) {
    return StateCheck::kNonFinite;
  }
  if (state->stamp < 0.0 || state->sent_time < 0.0 || state->stamp > kMaxStamp ||
      state->sent_time > kMaxStamp) {
    return StateCheck::kBadStamp;  // ros::Time cannot hold it (and would throw)
  }
  double* o = state->orientation;  // (w, x, y, z)
  Eigen::Quaterniond q(o[0], o[1], o[2], o[3]);
  if (!model::normalizedUnitQuaternion(q, quaternion_tolerance, &q)) {
    return StateCheck::kNonUnitQuaternion;  // finite here, so only "not unit"
  }
  o[0] = q.w();
  o[1] = q.x();
  o[2] = q.y();
  o[3] = q.z();
  return StateCheck::kOk;
}

const char* toString(RotorSpeedsCheck check) {
  switch (check) {
    case RotorSpeedsCheck::kOk:
      return "ok";
    case RotorSpeedsCheck::kWrongCount:
      return "wrong rotor count";
    case RotorSpeedsCheck::kNonFinite:
      return "non-finite value";
    case RotorSpeedsCheck::kBadStamp:
      return "stamp outside the ROS time range";
    case RotorSpeedsCheck::kOutOfRange:
      return "speed out of range";
  }
  return "unknown";
}

RotorSpeedsCheck checkRotorSpeeds(const pfc_lcm::rotor_speeds_t& speeds, int expected_count,
                                  double max_speed) {
  if (speeds.count != expected_count || static_cast<int>(speeds.speeds.size()) != expected_count) {
    return RotorSpeedsCheck::kWrongCount;
  }
  if (!finite(speeds.stamp) || !std::all_of(speeds.speeds.begin(), speeds.speeds.end(), finite)) {
    return RotorSpeedsCheck::kNonFinite;
  }
  if (speeds.stamp < 0.0 || speeds.stamp > kMaxStamp) {
    return RotorSpeedsCheck::kBadStamp;
  }
  const bool in_range = std::all_of(speeds.speeds.begin(), speeds.speeds.end(),
                                    [max_speed](double n) { return n >= 0.0 && n <= max_speed; });
  return in_range ? RotorSpeedsCheck::kOk : RotorSpeedsCheck::kOutOfRange;
}

}  // namespace passive_force_control::bridge
