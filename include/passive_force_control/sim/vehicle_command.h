#pragma once

namespace passive_force_control::sim {

/// What the vehicle's flight code sends to the autopilot (AttitudeThrust.msg): attitude
/// set point as ZYX Euler roll and pitch, a yaw rate and the collective thrust along z_B.
struct AttitudeThrustCommand {
  double roll = 0.0;      // rad
  double pitch = 0.0;     // rad
  double yaw_rate = 0.0;  // rad/s, about z_B
  double thrust = 0.0;    // N, along z_B
};

/// How MujocoWorld::setCommand treated a command.
enum class CommandResult {
  kAccepted,  // used as given
  kClamped,   // finite but out of range: limited to the autopilot's envelope, then used
  kRejected,  // NaN/Inf, bad stamp: ignored, the previous command stays in force
};

}  // namespace passive_force_control::sim
