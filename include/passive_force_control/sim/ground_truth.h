#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/rigid_body_state.h"

namespace passive_force_control::sim {

/// What the autopilot is doing with one vehicle.
enum class AutopilotMode {
  kNormal,           // following the latest command
  kFailsafeHold,     // command stream lost: level attitude, hover thrust, vertical speed ~ 0
  kFailsafeDescend,  // still lost after the hold time: level attitude, slow descent
};

const char* toString(AutopilotMode mode);

/// The simulated force sensor at a vehicle's bottom (ForceSensorConfig): the force the wires
/// tied to the bottom site exert on the vehicle, body axes [N], as the sensor reports it
/// (its filter, rate, noise, resolution and range). Held between samples.
struct ForceSensorReading {
  bool present = false;       // the scene enables the sensor and the vehicle has a bottom site
  std::uint64_t samples = 0;  // samples taken so far; a new value when this changes
  double stamp = 0.0;         // s, world time of the latest sample
  Eigen::Vector3d force = Eigen::Vector3d::Zero();       // N, body axes, the sensor's output
  Eigen::Vector3d true_force = Eigen::Vector3d::Zero();  // N, body axes, at `stamp`, unfiltered
};

/// Physics steps per control period (the world steps at 1 kHz, the control runs at 100 Hz).
inline constexpr int kPhysicsStepsPerControlPeriod = 10;

/// The contact force on a vehicle in one physics step: every contact of one of its geoms with
/// another body's geom (a wall, the floor, a payload), summed, as MuJoCo's solver applied it
/// in that step.
struct ContactSample {
  double time = 0.0;  // s, world time at the start of the step (the state the force acted on)
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // N, world frame, on the vehicle
  int contacts = 0;                                 // active contact points in the step
};

/// True state of one vehicle (body origin = centre of mass) and the true external wrench on it.
struct VehicleTruth {
  std::string name;
  model::RigidBodyState state;
  /// Every force on the vehicle that is not its own rotors or gravity: contacts, wires
  /// (constraint forces of its free joint), passive forces and wind. Force in the world frame,
  /// yaw torque about z_B (the convention of the estimator). The MEAN over the physics steps of
  /// the last control period, each step's value as the integrator applied it: the impulse of
  /// the period divided by its length, what a 100 Hz estimator can see. A taut wire's soft
  /// limit may chatter faster than 10 ms; this mean does not alias it.
  model::ExternalWrench external_wrench;
  /// The full external torque about the centre of mass, body frame [N m], period mean.
  Eigen::Vector3d external_torque_body = Eigen::Vector3d::Zero();
  /// The same two at the instant t_k (a forward pass at the end of the period). Consistent
  /// with the state and the geometry at t_k, but it samples any chatter.
  model::ExternalWrench external_wrench_instant;
  Eigen::Vector3d external_torque_body_instant = Eigen::Vector3d::Zero();
  /// The contact force of every physics step of the last control period, in step order
  /// (contact_sample_count of them; 0 before the first period): a contact's onset at 1 kHz.
  /// Part of external_wrench, which also holds wires, wind and passive forces.
  std::array<ContactSample, kPhysicsStepsPerControlPeriod> contact_samples{};
  int contact_sample_count = 0;
  model::RotorVector rotor_speeds = model::RotorVector::Zero();           // rad/s, true
  model::RotorVector rotor_speed_setpoints = model::RotorVector::Zero();  // from the mixer
  AutopilotMode mode = AutopilotMode::kNormal;
  ForceSensorReading force_sensor;
  /// The autopilot's own attitude estimate (equal to the truth when ImuConfig is disabled).
  Eigen::Quaterniond autopilot_attitude = Eigen::Quaterniond::Identity();
  double thrust_scale = 1.0;  // battery sag: true thrust constant / its value at t = 0
};

/// The transported object, when the scene has one (a body named by WorldConfig::payload_body).
struct PayloadTruth {
  bool present = false;
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // world, body origin
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();          // world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();  // body
};

/// A wire: a spatial tendon with an upper length limit (slack below it).
struct WireTruth {
  std::string name;
  double tension = 0.0;          // N, >= 0, the length-limit constraint's force, period mean
  double tension_instant = 0.0;  // N, >= 0, the same at the instant t_k
  double length = 0.0;           // m, current end-to-end length along its path
  double max_length = 0.0;       // m, the limit (rest length of the taut wire)
};

/// Everything the world knows that the flight code does not.
struct GroundTruth {
  double time = 0.0;                   // s, world time the values refer to
  std::uint64_t step = 0;              // control step k (0 before the first stepControlPeriod)
  std::vector<VehicleTruth> vehicles;  // in the order of MujocoWorld::vehicleNames()
  PayloadTruth payload;
  std::vector<WireTruth> wires;  // in the order of the scene's wire tendons
};

/// Output of an estimator stand-in (mocap or visual-inertial), at 100 Hz.
struct StateEstimate {
  double stamp = 0.0;  // s, the time the estimate describes (world time minus latency)
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // world
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body -> world
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();       // body
};

/// Noisy rotor-speed readings as the autopilot reports them.
struct RotorSpeedMeasurement {
  double stamp = 0.0;                                      // s
  model::RotorVector speeds = model::RotorVector::Zero();  // rad/s, magnitudes, >= 0
};

/// Bad-input and health counters (monotonic).
struct WorldCounters {
  std::uint64_t physics_steps = 0;
  std::uint64_t control_steps = 0;
  std::uint64_t accepted_commands = 0;
  std::uint64_t clamped_commands = 0;
  std::uint64_t rejected_commands = 0;
  std::uint64_t failsafe_activations = 0;  // transitions kNormal -> kFailsafeHold
  std::uint64_t mujoco_warnings = 0;       // MuJoCo's own warnings in this world's mjData
};

}  // namespace passive_force_control::sim
