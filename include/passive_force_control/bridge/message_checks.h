#pragma once

#include <string>

#include <pfc_lcm/rotor_speeds_t.hpp>
#include <pfc_lcm/vehicle_state_t.hpp>

#include "passive_force_control/model/firefly_parameters.h"

namespace passive_force_control::bridge {

/// Roll, pitch, yaw rate and thrust as the autopilot's attitude loop takes them.
struct AttitudeThrustValues {
  double roll = 0.0;      // rad
  double pitch = 0.0;     // rad
  double yaw_rate = 0.0;  // rad/s
  double thrust = 0.0;    // N
};

/// What a command may ask of the autopilot. Values beyond are clamped (the vehicle can fly the
/// clamped command); non-finite values are rejected (nothing sensible to clamp them to).
struct CommandLimits {
  double max_tilt = 0.6;      // rad, |roll| and |pitch|
  double max_yaw_rate = 2.0;  // rad/s
  double min_thrust = 0.0;    // N
  double max_thrust = 0.0;    // N

  /// Thrust range of the vehicle (0 .. 6 k_n n_max^2) with the given attitude limits.
  static CommandLimits forVehicle(const model::FireflyParameters& vehicle, double max_tilt,
                                  double max_yaw_rate);
  /// Throws ParameterError (keys prefixed with `prefix`) for impossible limits.
  void validate(const std::string& prefix = "") const;
};

enum class CommandCheck { kOk, kClamped, kRejectedNonFinite };
const char* toString(CommandCheck check);

/// Clamps `command` into `limits` in place; a non-finite field rejects it untouched.
CommandCheck sanitizeCommand(const CommandLimits& limits, AttitudeThrustValues* command);

enum class StateCheck { kOk, kNonFinite, kBadStamp, kNonUnitQuaternion };
const char* toString(StateCheck check);

/// Stamps are seconds of ROS time: 0 .. kMaxStamp (ros::Time's 32-bit range, with margin).
constexpr double kMaxStamp = 4.0e9;

/// Checks a state estimate. A quaternion whose norm is within `quaternion_tolerance` of 1 is
/// renormalized in place (rounding); farther off it is rejected, never silently "fixed".
StateCheck checkVehicleState(double quaternion_tolerance, pfc_lcm::vehicle_state_t* state);

enum class RotorSpeedsCheck { kOk, kWrongCount, kNonFinite, kBadStamp, kOutOfRange };
const char* toString(RotorSpeedsCheck check);

/// Exactly `expected_count` finite speeds in [0, max_speed] (max_speed includes the margin a
/// noisy reading of a saturated rotor needs).
RotorSpeedsCheck checkRotorSpeeds(const pfc_lcm::rotor_speeds_t& speeds, int expected_count,
                                  double max_speed);

}  // namespace passive_force_control::bridge
