#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/sim/ground_truth.h"
#include "passive_force_control/sim/vehicle_command.h"
#include "passive_force_control/sim/world_config.h"

// MuJoCo's types, declared so that users of this header need not include mujoco.h.
struct mjModel_;
struct mjData_;

namespace passive_force_control::sim {

/// A MuJoCo error (scene does not parse, model inconsistent with the config, solver failure).
/// MuJoCo's own error handler is replaced so that its errors become this exception.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The MuJoCo 2.2 world that plays the vehicle hardware: Fireflies (motors, rotor forces,
/// autopilot), payload, wires and scripted actors, stepped at 1 kHz. No ROS, no LCM: the
/// MujocoWorld nodelet wraps it. Single-threaded and deterministic: the same config and seed
/// and the same sequence of calls give bit-identical results. Lockstep is the caller's business.
///
/// Typical loop at control step k:
///   est = world.stateEstimate(i); n = world.measuredRotorSpeeds(i);   // send to vehicle i
///   world.setCommand(i, cmd_i, est.stamp);                            // its answer
///   world.stepControlPeriod();                                        // 10 physics steps
class MujocoWorld {
 public:
  /// Loads the scene and the Firefly parameters; throws ParameterError (bad config) or
  /// MujocoError (scene does not load, a vehicle body is missing, ...).
  explicit MujocoWorld(const WorldConfig& config);
  ~MujocoWorld();
  MujocoWorld(const MujocoWorld&) = delete;
  MujocoWorld& operator=(const MujocoWorld&) = delete;

  const WorldConfig& config() const;
  const std::vector<std::string>& vehicleNames() const;
  int vehicleCount() const;
  /// Index of a vehicle name; throws std::invalid_argument naming the known vehicles.
  int vehicleIndex(const std::string& name) const;

  double time() const;                            // s, world time
  std::uint64_t step() const;                     // control steps done
  double controlPeriod() const { return 0.01; }   // s, 100 Hz
  double physicsPeriod() const { return 0.001; }  // s, 1 kHz
  int physicsStepsPerControlPeriod() const { return 10; }

  /// The Firefly parameters the flight code uses (config/firefly.yaml, unperturbed) ...
  const model::FireflyParameters& nominalParameters() const;
  /// ... and those of the simulated vehicle (mismatch applied, physical inertia).
  const model::FireflyParameters& trueParameters(int vehicle) const;

  /// Hands a command to vehicle `vehicle`'s autopilot. `stamp` is the world time the command
  /// was computed for (the estimate's stamp). NaN/Inf values, a non-finite stamp, a stamp in
  /// the future or older than the last accepted one are rejected; finite values outside the
  /// envelope (tilt, yaw rate, 0..max thrust) are clamped. Counted either way. Throws
  /// std::out_of_range for a bad vehicle index.
  CommandResult setCommand(int vehicle, const AttitudeThrustCommand& command, double stamp);

  /// Advances 10 physics steps (10 ms): autopilot + mixer + motors at 1 kHz, actors, MuJoCo.
  /// Throws MujocoError if MuJoCo fails.
  void stepControlPeriod();

  /// The estimator stand-in's output for the current control step.
  const StateEstimate& stateEstimate(int vehicle) const;
  /// False while an odometry_dropout fault holds this step's estimate back: the caller must
  /// not send stateEstimate(vehicle) this step (docs/faults.md).
  bool stateEstimateAvailable(int vehicle) const;
  /// lcm_loss and lcm_delay for this step's packets of the vehicle (docs/faults.md): the link
  /// (bridge::LockstepWorld) applies them at the world's end.
  const LinkFaults& linkFaults(int vehicle) const;
  /// Faults of config().faults active at time().
  int activeFaultCount() const;
  const RotorSpeedMeasurement& measuredRotorSpeeds(int vehicle) const;
  const GroundTruth& groundTruth() const;
  AutopilotMode autopilotMode(int vehicle) const;
  const WorldCounters& counters() const;

  /// A checkpoint of everything that evolves (docs/faults.md, "world_restart"): MuJoCo's state
  /// and what the forward pass starts from, the motors, every vehicle's autopilot, IMU,
  /// estimator stand-in and noise streams, the force sensors, the faults' wire and snag state,
  /// the actors' gusts, the step counter and counters. A world constructed from the same
  /// config (same scene, same seed) that restores it continues bit for bit as this one would.
  /// In the format of world_checkpoint.h.
  std::vector<std::uint8_t> checkpoint() const;
  /// Restores a checkpoint(): the outputs (ground truth, estimates, rotor speeds) are then
  /// those of the world that wrote it, at its step. Throws CheckpointError naming the
  /// problem (truncated, wrong magic or version, corrupt, another scene, another vehicle
  /// count); then this world is as it was before the call.
  void restore(const std::uint8_t* data, std::size_t size);
  /// checkpoint() into a file / restore() from a file (CheckpointError: also a missing or
  /// unreadable file, naming the path).
  void saveCheckpoint(const std::string& path) const;
  void restoreCheckpoint(const std::string& path);

  /// Advanced use (tests, render tool): the underlying MuJoCo model and data.
  const ::mjModel_* mujocoModel() const;
  const ::mjData_* mujocoData() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// Replaces MuJoCo's process-wide error/warning handlers (idempotent, thread-safe): errors
/// throw MujocoError, warnings are printed once per kind to stderr and counted.
void installMujocoHandlers();

}  // namespace passive_force_control::sim
