#pragma once

#include "passive_force_control/model/firefly_parameters.h"
#include "passive_force_control/model/rigid_body_state.h"
#include "passive_force_control/model/rotor_allocation.h"
#include "passive_force_control/sim/ground_truth.h"
#include "passive_force_control/sim/vehicle_command.h"
#include "passive_force_control/sim/world_config.h"

namespace passive_force_control::sim {

class CheckpointWriter;
class CheckpointReader;

/// The Firefly's low-level autopilot: attitude loop and mixer at 1 kHz, fed by its own
/// (here: perfect) IMU attitude, with the nominal vehicle model it was tuned for, and the
/// failsafe of a real autopilot when the command stream stops.
class Autopilot {
 public:
  Autopilot(const model::FireflyParameters& nominal, const AutopilotConfig& config);

  /// Limits a finite command to the envelope (tilt, yaw rate, 0..max thrust); returns true if
  /// it changed anything. The caller rejects non-finite commands before.
  bool clampToEnvelope(AttitudeThrustCommand& command) const;

  /// A (valid, clamped) command computed for world time `stamp`; ends a failsafe.
  void setCommand(const AttitudeThrustCommand& command, double stamp);
  /// Hover: level attitude at the nominal hover thrust, as of `stamp`.
  void setHover(double stamp);

  /// One 1 kHz update at world time `time`: rotor speed set points for the true `state`.
  /// Returns true when this update entered the failsafe.
  bool update(double time, const model::RigidBodyState& state);

  const model::RotorVector& rotorSpeedSetpoints() const { return setpoints_; }
  AutopilotMode mode() const { return mode_; }
  double lastCommandStamp() const { return last_stamp_; }

  /// The mixer with priorities, as on real autopilots: thrust and roll/pitch torque first,
  /// the yaw torque scaled down to what the rotors can still give within 0..max speed.
  model::RotorVector mix(const model::RotorWrench& wrench) const;

  /// The command, its stamp, the failsafe's mode and start, the set points (the nominal
  /// model and the config come from the constructor). restore() refuses an unknown mode.
  void save(CheckpointWriter& w) const;
  void restore(CheckpointReader& r);

 private:
  model::FireflyParameters nominal_;
  model::RotorAllocation allocation_;
  Eigen::Matrix<double, model::kRotorCount, 4> mixer_;  // pseudo-inverse of K A (eq. 1-2)
  AutopilotConfig config_;
  AttitudeThrustCommand command_;
  double last_stamp_ = 0.0;
  double failsafe_start_ = 0.0;
  AutopilotMode mode_ = AutopilotMode::kNormal;
  model::RotorVector setpoints_ = model::RotorVector::Zero();
};

}  // namespace passive_force_control::sim
